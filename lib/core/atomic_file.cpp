#include "core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace shearagg {

namespace fs = std::filesystem;

namespace {

// A temporary name beside `path` (same folder, so the rename is atomic); Error(Io) if the
// folder does not exist.
std::string temporary_beside(const std::string& path) {
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(ErrorKind::Io, "cannot write " + path + ": folder " + dir.string() + " does not exist");
  return (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
}

void write_text(const std::string& tmp, const std::string& text) {
  std::ofstream out(tmp, std::ios::binary);
  if (!out) fail(ErrorKind::Io, "cannot open " + tmp + " for writing");
  out << text;
  out.flush();
  out.close();  // a failed close (full disk, file-size limit) sets failbit too
  if (!out) fail(ErrorKind::Io, "cannot write " + tmp + " (disk full or file-size limit?)");
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_beside(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (const Error& e) {
    fs::remove(tmp, ec);
    // Name the file the user asked for, not only the temporary.
    if (e.kind() == ErrorKind::Io) fail(ErrorKind::Io, "cannot write " + path + ": " + e.what());
    throw;
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    fs::remove(tmp, ec);
    fail(ErrorKind::Io, "cannot rename " + tmp + " to " + path + ": " + std::strerror(e));
  }
}

void require_writable_folder(const std::string& path) {
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(ErrorKind::Io, "cannot write " + path + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    fail(ErrorKind::Io,
         "cannot write " + path + ": folder " + dir.string() + " is not writable (" + std::strerror(errno) + ")");
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) { write_text(tmp, text); });
}

void write_text_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> tmps;
  std::error_code ec;
  auto remove_all = [&](const std::vector<std::string>& paths) {
    for (const auto& p : paths) fs::remove(p, ec);
  };
  try {
    for (const auto& [path, text] : files) {
      const std::string tmp = temporary_beside(path);
      tmps.push_back(tmp);
      write_text(tmp, text);
    }
    for (const auto& [path, text] : files)
      if (fs::is_directory(path, ec)) fail(ErrorKind::Io, "cannot write " + path + ": it is a folder");
  } catch (...) {
    remove_all(tmps);
    throw;
  }
  std::vector<std::string> done;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (std::rename(tmps[k].c_str(), files[k].first.c_str()) != 0) {
      const int e = errno;
      remove_all(std::vector<std::string>(tmps.begin() + static_cast<std::ptrdiff_t>(k), tmps.end()));
      remove_all(done);
      fail(ErrorKind::Io,
           "cannot rename " + tmps[k] + " to " + files[k].first + ": " + std::strerror(e) + " (no output written)");
    }
    done.push_back(files[k].first);
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code e1, e2;
  if (fs::weakly_canonical(fs::absolute(a), e1) == fs::weakly_canonical(fs::absolute(b), e2) && !e1 && !e2) return true;
  std::error_code e3;
  return fs::exists(a, e3) && fs::exists(b, e3) && fs::equivalent(a, b, e3) && !e3;
}

namespace {
bool usable(const std::string& p) { return !p.empty() && p != "-"; }
}  // namespace

void require_distinct_inputs(const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < inputs.size(); ++i)
    for (std::size_t j = i + 1; j < inputs.size(); ++j)
      if (usable(inputs[i]) && usable(inputs[j]) && same_file(inputs[i], inputs[j]))
        fail(ErrorKind::Usage, "input file " + inputs[j] + " is given twice (also as " + inputs[i] + ")");
}

void require_distinct_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (!usable(outputs[i])) continue;
    for (const auto& in : inputs)
      if (usable(in) && same_file(outputs[i], in))
        fail(ErrorKind::Usage, "output file " + outputs[i] + " is the input file " + in + " (it would be overwritten)");
    for (size_t j = i + 1; j < outputs.size(); ++j)
      if (usable(outputs[j]) && same_file(outputs[i], outputs[j]))
        fail(ErrorKind::Usage, "output files " + outputs[i] + " and " + outputs[j] + " are the same file");
  }
}

}  // namespace shearagg
