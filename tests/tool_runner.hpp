// Runs a real tool executable from a test and captures exit code, stdout, stderr.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace shearagg::testing {

struct ToolRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `args` is appended to the tool path as a shell command line.
inline ToolRun run_tool(const std::string& tool, const std::string& args, const std::string& workdir) {
  const std::string out = workdir + "/.stdout", err = workdir + "/.stderr";
  const std::string cmd = "cd '" + workdir + "' && '" + std::string(SHEARAGG_TOOL_DIR) + "/" + tool + "' " + args +
                          " >'" + out + "' 2>'" + err + "'";
  const int st = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// A fresh empty folder under the build tree for one test.
inline std::string scratch_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("shearagg-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

// Files in `dir` other than the given inputs (to check that nothing partial is left).
inline int count_files(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace shearagg::testing
