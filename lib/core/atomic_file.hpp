// Write-then-rename: every output file of the project is written to a temporary
// file in the target folder and renamed into place only when complete, so an
// interrupted or failing tool never leaves a truncated output behind.
#pragma once
#include <functional>
#include <string>

namespace shearagg {

// Calls write(tmp_path) with a unique temporary path in the folder of `path`, then
// renames it to `path`. If write throws, the temporary is removed and the exception
// propagates; `path` is untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp_path)>& write);

// Convenience: atomically write a text file.
void write_text_atomically(const std::string& path, const std::string& text);

// Reads a whole text file; throws Error(Input) naming the file if it cannot.
std::string read_text_file(const std::string& path);

}  // namespace shearagg
