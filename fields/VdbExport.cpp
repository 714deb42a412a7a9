// FIELD.vdb writer and reader (CONTRACT.md): three grids over one shared transform.
#include "fields/VdbExport.h"

#include <algorithm>
#include <memory>
#include <streambuf>
#include <sstream>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/io/Stream.h>
#include <openvdb/tools/Prune.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "fields/SdfVolume.h"

#include "geometry/AtomicWrite.h"
#include "geometry/Error.h"

namespace clamber {
namespace {

// Builds a sparse grid from a dense block, leaf by leaf: each 8^3 block of the index space
// that holds a kept cell becomes one leaf, filled in place and attached to the tree, so no
// voxel goes through a tree traversal (setValueOn through an accessor, per voxel, took 4 s of
// the 20 x 8 x 20 m building's 66 M cells at 5 cm: docs/fields.md). Tasks take slabs of
// leaf layers along k and build their own trees; the trees' leaves are disjoint, so merging
// them moves leaves without touching voxels.
template <class GridT, class T, class Keep, class Value>
typename GridT::Ptr sparseFromDense(const DenseGrid<T>& dense, typename GridT::ValueType background,
                                    Keep keep, Value value) {
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;
  constexpr int kLeaf = int(LeafT::DIM);  // 8
  const CellBox box = dense.box;
  const glm::ivec3 dims = box.dims();
  auto floorToLeaf = [](int v) { return v >= 0 ? v - v % kLeaf : -((-v + kLeaf - 1) / kLeaf) * kLeaf; };
  const glm::ivec3 first(floorToLeaf(box.min.x), floorToLeaf(box.min.y), floorToLeaf(box.min.z));
  auto build = [&](const tbb::blocked_range<int>& layers, typename TreeT::Ptr tree) {
    for (int layer = layers.begin(); layer != layers.end(); ++layer) {
      const int z0 = first.z + layer * kLeaf;
      for (int y0 = first.y; y0 <= box.max.y; y0 += kLeaf)
        for (int x0 = first.x; x0 <= box.max.x; x0 += kLeaf) {
          std::unique_ptr<LeafT> leaf;
          for (int z = std::max(z0, box.min.z); z < std::min(z0 + kLeaf, box.max.z + 1); ++z)
            for (int y = std::max(y0, box.min.y); y < std::min(y0 + kLeaf, box.max.y + 1); ++y) {
              const int xFrom = std::max(x0, box.min.x), xTo = std::min(x0 + kLeaf, box.max.x + 1);
              const T* row = dense.values.data() +
                             ((std::size_t(z - box.min.z) * std::size_t(dims.y) + std::size_t(y - box.min.y)) *
                              std::size_t(dims.x)) + std::size_t(xFrom - box.min.x);
              for (int x = xFrom; x < xTo; ++x, ++row) {
                if (!keep(*row)) continue;
                if (!leaf) leaf = std::make_unique<LeafT>(openvdb::Coord(x0, y0, z0), background, false);
                leaf->setValueOn(LeafT::coordToOffset(openvdb::Coord(x, y, z)), value(*row));
              }
            }
          if (leaf) tree->addLeaf(leaf.release());
        }
    }
    return tree;
  };
  typename TreeT::Ptr tree;
  const int layerCount = box.cellCount() > 0 ? (box.max.z - first.z) / kLeaf + 1 : 0;
  if (layerCount > 0) {
    // The identity is a null tree: each task makes its own before writing.
    tree = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, layerCount, 1), typename TreeT::Ptr(),
        [&](const tbb::blocked_range<int>& layers, typename TreeT::Ptr partial) {
          if (!partial) partial = std::make_shared<TreeT>(background);
          return build(layers, partial);
        },
        [](typename TreeT::Ptr a, typename TreeT::Ptr b) {
          if (!a) return b;
          if (b) a->merge(*b);  // disjoint leaves: moved, not copied
          return a;
        });
  }
  if (!tree) tree = std::make_shared<TreeT>(background);
  openvdb::tools::prune(*tree);
  return GridT::create(tree);
}

// An output stream buffer appending to a string reserved up front, so that serialising
// a large field neither regrows (and copies) its buffer step by step nor copies it out at
// the end, as std::ostringstream does (about 1 s and 100 MB for the building's field).
class StringSink : public std::streambuf {
 public:
  explicit StringSink(std::size_t reserve) { text_.reserve(reserve); }
  std::string take() { return std::move(text_); }

 protected:
  std::streamsize xsputn(const char* data, std::streamsize count) override {
    text_.append(data, std::size_t(count));
    return count;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) text_.push_back(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }

 private:
  std::string text_;
};

void addFieldMetadata(openvdb::MetaMap& meta, const GridFrame& frame, const CellBox& box,
                      const glm::dvec3& goal) {
  meta.insertMeta("goal", openvdb::Vec3DMetadata(openvdb::Vec3d(goal.x, goal.y, goal.z)));
  meta.insertMeta("voxel_size", openvdb::DoubleMetadata(frame.voxelSize));
  meta.insertMeta("units", openvdb::StringMetadata("m"));
  // Extension: the dense box the field was computed over (inclusive cell bounds).
  meta.insertMeta("box_min", openvdb::Vec3IMetadata(openvdb::Vec3i(box.min.x, box.min.y, box.min.z)));
  meta.insertMeta("box_max", openvdb::Vec3IMetadata(openvdb::Vec3i(box.max.x, box.max.y, box.max.z)));
}

template <class GridT>
typename GridT::Ptr readGrid(openvdb::io::File& file, const std::string& path, const std::string& name) {
  if (!file.hasGrid(name)) throw InputError(path, "no grid named '" + name + "'");
  auto grid = openvdb::gridPtrCast<GridT>(file.readGrid(name));
  if (!grid) throw InputError(path, "grid '" + name + "' has the wrong value type");
  return grid;
}

}  // namespace

std::string fieldVdbBytes(const std::string& path, const VoxelField& voxels, const DistanceMap& distance,
                          const glm::dvec3& goalWorld) {
  initializeOpenVdb();
  const openvdb::math::Transform::Ptr transform = transformOf(voxels.frame);

  auto occupancy = sparseFromDense<openvdb::BoolGrid>(
      voxels.occupancy, false, [](std::uint8_t v) { return v != 0; }, [](std::uint8_t) { return true; });
  auto distanceGrid = sparseFromDense<openvdb::FloatGrid>(
      distance.distance, kUnreached, [](float v) { return v >= 0.0f; }, [](float v) { return v; });
  // A shallow copy shares the tree and lets us name it without touching the VoxelField.
  openvdb::FloatGrid::Ptr sdf = voxels.sdf && voxels.sdf->grid
                                    ? voxels.sdf->grid->copy()
                                    : openvdb::FloatGrid::create(float(3.0 * voxels.frame.voxelSize));

  occupancy->setName("occupancy");
  distanceGrid->setName("distance");
  sdf->setName("sdf");
  occupancy->setGridClass(openvdb::GRID_UNKNOWN);
  distanceGrid->setGridClass(openvdb::GRID_UNKNOWN);
  sdf->setGridClass(openvdb::GRID_LEVEL_SET);

  openvdb::MetaMap fileMeta;
  addFieldMetadata(fileMeta, voxels.frame, voxels.occupancy.box, goalWorld);
  openvdb::GridPtrVec grids{occupancy, distanceGrid, sdf};
  for (const openvdb::GridBase::Ptr& grid : grids) {
    grid->setTransform(transform);
    addFieldMetadata(*grid, voxels.frame, voxels.occupancy.box, goalWorld);
  }

  // Serialised in memory, then written by the checked writer: io::File ignores failed
  // writes (a full disk left a truncated .vdb and exit 0).
  // Reserved for the uncompressed values (an upper bound: leaves are compressed).
  std::size_t reserve = 1 << 16;
  for (const openvdb::GridBase::Ptr& grid : grids) reserve += grid->memUsage();
  StringSink sink(reserve);
  std::ostream bytes(&sink);
  try {
    openvdb::io::Stream(bytes).write(grids, fileMeta);
  } catch (const openvdb::Exception& e) {
    throw InputError(path, std::string("cannot write VDB: ") + e.what());
  }
  if (!bytes) throw InputError(path, "cannot write VDB: serialisation failed");
  return sink.take();
}

void writeFieldVdb(const std::string& path, const VoxelField& voxels, const DistanceMap& distance,
                   const glm::dvec3& goalWorld) {
  writeTextAtomically(path, fieldVdbBytes(path, voxels, distance, goalWorld));
}

FieldReadback readFieldVdb(const std::string& path) {
  initializeOpenVdb();
  openvdb::io::File file(path);
  try {
    file.open();
  } catch (const openvdb::Exception& e) {
    throw InputError(path, std::string("cannot read VDB: ") + e.what());
  }
  const auto occupancy = readGrid<openvdb::BoolGrid>(file, path, "occupancy");
  const auto distance = readGrid<openvdb::FloatGrid>(file, path, "distance");
  const auto sdf = readGrid<openvdb::FloatGrid>(file, path, "sdf");
  const openvdb::MetaMap::Ptr meta = file.getMetadata();
  file.close();

  FieldReadback out;
  if (auto goal = meta->getMetadata<openvdb::Vec3DMetadata>("goal"))
    out.goal = glm::dvec3(goal->value().x(), goal->value().y(), goal->value().z());
  if (auto units = meta->getMetadata<openvdb::StringMetadata>("units")) out.units = units->value();
  const openvdb::math::Transform& transform = distance->transform();
  out.voxelSize = transform.voxelSize()[0];
  if (auto voxelSize = meta->getMetadata<openvdb::DoubleMetadata>("voxel_size")) out.voxelSize = voxelSize->value();

  const openvdb::Vec3d origin = transform.indexToWorld(openvdb::Vec3d(0, 0, 0));
  auto axis = [&](double i, double j, double k) {
    const openvdb::Vec3d d = (transform.indexToWorld(openvdb::Vec3d(i, j, k)) - origin) / out.voxelSize;
    return glm::dvec3(d.x(), d.y(), d.z());
  };
  out.frame.voxelSize = out.voxelSize;
  out.frame.origin = glm::dvec3(origin.x(), origin.y(), origin.z());
  out.frame.axisU = axis(1, 0, 0);
  out.frame.axisV = axis(0, 1, 0);
  out.frame.axisW = axis(0, 0, 1);
  out.sameTransform = occupancy->transform() == transform && sdf->transform() == transform;
  out.sdfIsLevelSet = sdf->getGridClass() == openvdb::GRID_LEVEL_SET;

  CellBox box;
  auto boxMin = meta->getMetadata<openvdb::Vec3IMetadata>("box_min");
  auto boxMax = meta->getMetadata<openvdb::Vec3IMetadata>("box_max");
  if (boxMin && boxMax) {
    box.min = glm::ivec3(boxMin->value().x(), boxMin->value().y(), boxMin->value().z());
    box.max = glm::ivec3(boxMax->value().x(), boxMax->value().y(), boxMax->value().z());
  } else {  // a file from elsewhere: the union of what is active
    openvdb::CoordBBox active = occupancy->evalActiveVoxelBoundingBox();
    active.expand(distance->evalActiveVoxelBoundingBox());
    if (!active.empty()) {
      box.min = glm::ivec3(active.min().x(), active.min().y(), active.min().z());
      box.max = glm::ivec3(active.max().x(), active.max().y(), active.max().z());
    }
  }

  out.occupancy = DenseGrid<std::uint8_t>(box, 0);
  out.distance = DenseGrid<float>(box, kUnreached);
  out.sdf = DenseGrid<float>(box, 0.0f);
  auto occupancyAccessor = occupancy->getConstAccessor();
  auto distanceAccessor = distance->getConstAccessor();
  auto sdfAccessor = sdf->getConstAccessor();
  for (int k = box.min.z; k <= box.max.z; ++k)
    for (int j = box.min.y; j <= box.max.y; ++j)
      for (int i = box.min.x; i <= box.max.x; ++i) {
        const openvdb::Coord c(i, j, k);
        bool occupied = false;
        if (occupancyAccessor.probeValue(c, occupied) && occupied) out.occupancy.at({i, j, k}) = 1;
        float d = 0.0f;
        if (distanceAccessor.probeValue(c, d)) out.distance.at({i, j, k}) = d;
        out.sdf.at({i, j, k}) = sdfAccessor.getValue(c);
      }
  return out;
}

}  // namespace clamber
