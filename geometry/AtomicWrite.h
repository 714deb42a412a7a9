#pragma once
// Outputs appear complete or not at all.
//
// OutputSet stages every file a run writes and puts them in place together: commit() writes
// each to a temporary name beside its target, checks every write, fsyncs, and only when ALL
// of them are on disk renames each into place (then fsyncs the folders). When any write
// fails (full disk, unwritable folder, a writer that throws) every temporary is removed,
// no target is touched (an old file stays as it was) and commit throws InputError
// ("out/motion.bvh: cannot write: No space left on device"), which the CLI reports as one
// line and exit 2. Renames happen only after every byte is written, in each file's own
// folder, so they need no space.
//
// A command adds files in any order, then commits once:
//   OutputSet outputs;
//   outputs.addText(folder / "motion.json", motionText);
//   outputs.add(path, [&](const std::string& temporary) { library.writeTo(temporary); });
//   outputs.commit();

#include <functional>
#include <string>
#include <vector>

namespace clamber {

class OutputSet {
 public:
  using Writer = std::function<void(const std::string& temporaryPath)>;

  // Bytes to write to `path`.
  void addText(const std::string& path, std::string contents);
  // A writer that creates `temporaryPath` itself (a library's own file writer); throwing
  // from it fails the set. Its file is fsynced and checked after it returns.
  void add(const std::string& path, Writer writer);
  // Writes, syncs and renames every staged file (see above); the set is empty afterwards.
  void commit();
  bool empty() const { return entries_.empty(); }

 private:
  struct Entry {
    std::string path;
    std::string contents;
    Writer writer;  // when empty, `contents` is written
  };
  std::vector<Entry> entries_;
};

// One file through an OutputSet.
void writeFileAtomically(const std::string& path, const OutputSet::Writer& write);
void writeTextAtomically(const std::string& path, const std::string& contents);

}  // namespace clamber
