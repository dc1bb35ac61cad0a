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

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(ErrorKind::Io, "cannot write " + path + ": folder " + dir.string() + " does not exist");
  // Unique name in the same folder (same file system, so rename is atomic).
  std::string tmp = (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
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
    fail(ErrorKind::Io, "cannot write " + path + ": folder " + dir.string() + " is not writable (" +
                            std::strerror(errno) + ")");
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) fail(ErrorKind::Io, "cannot open " + tmp + " for writing");
    out << text;
    out.flush();
    out.close();  // a failed close (full disk, file-size limit) sets failbit too
    if (!out) fail(ErrorKind::Io, "cannot write " + tmp + " (disk full or file-size limit?)");
  });
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void require_distinct_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  namespace fs = std::filesystem;
  auto usable = [](const std::string& p) { return !p.empty() && p != "-"; };
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code e1, e2;
    if (fs::weakly_canonical(fs::absolute(a), e1) == fs::weakly_canonical(fs::absolute(b), e2) && !e1 && !e2)
      return true;
    std::error_code e3;
    return fs::exists(a, e3) && fs::exists(b, e3) && fs::equivalent(a, b, e3) && !e3;
  };
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (!usable(outputs[i])) continue;
    for (const auto& in : inputs)
      if (usable(in) && same(outputs[i], in))
        fail(ErrorKind::Usage, "output file " + outputs[i] + " is the input file " + in + " (it would be overwritten)");
    for (size_t j = i + 1; j < outputs.size(); ++j)
      if (usable(outputs[j]) && same(outputs[i], outputs[j]))
        fail(ErrorKind::Usage, "output files " + outputs[i] + " and " + outputs[j] + " are the same file");
  }
}

}  // namespace shearagg
