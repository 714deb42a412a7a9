# The `clamber` Python package: clamber/__init__.py over the compiled clamber._core.
# Built into ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python imports it from the build tree).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/clamber)
pybind11_add_module(clamber_python MODULE module.cpp)
set_target_properties(clamber_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(clamber_python PRIVATE clamber_core clamber_fields clamber_geometry)

foreach(file __init__.py __init__.pyi py.typed)
  configure_file(clamber/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Installed as PREFIX/lib/pythonX.Y/dist-packages/clamber where the interpreter is Debian's
# (which searches /usr/local/lib/pythonX.Y/dist-packages), site-packages elsewhere.
if(NOT CLAMBER_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import site; print('dist-packages' if any(p.endswith('dist-packages') for p in site.getsitepackages()) else 'site-packages')"
    OUTPUT_VARIABLE packages_folder OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(CLAMBER_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${packages_folder})
endif()
install(TARGETS clamber_python LIBRARY DESTINATION ${CLAMBER_PYTHON_INSTALL_DIR}/clamber COMPONENT python)
install(FILES clamber/__init__.py clamber/__init__.pyi clamber/py.typed
        DESTINATION ${CLAMBER_PYTHON_INSTALL_DIR}/clamber COMPONENT python)

# viewer.html's template beside the module, so Result.save writes viewer.html as `clamber plan` does.
if(TARGET clamber_viewer)
  add_custom_command(TARGET clamber_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_BINARY_DIR}/tools/clamber-viewer.html ${package_dir}/)
  add_dependencies(clamber_python clamber_viewer)
  install(FILES ${CMAKE_BINARY_DIR}/tools/clamber-viewer.html DESTINATION ${CLAMBER_PYTHON_INSTALL_DIR}/clamber COMPONENT python)
endif()

