// The one error format of every shearagg tool (GDAL/samtools style): a thin main
// parses its arguments with CLI11, calls the library, and this wrapper maps
// failures to "tool: message" on stderr and the exit codes of docs/tools.md:
//   0 success, 2 usage, 3 bad input file, 4 bad config, 5 numerical failure,
//   6 inputs that do not belong together, 7 cannot write output, 10 internal error.
#pragma once
#include <CLI/CLI.hpp>
#include <csignal>
#include <functional>
#include <iostream>
#include <string>

#include "core/error.hpp"
#include "core/formats.hpp"
#include "core/version.hpp"

namespace shearagg {

inline void add_standard_flags(CLI::App& app) {
  app.set_version_flag("--version", std::string("shearagg ") + kVersion + " (" + formats::version_note() + ")");
}

// An option that was renamed so that every name has one meaning across the tools
// (docs/tools.md, "Conventions"). The old name stays only to say what replaced it: given,
// with or without a value, it is a usage error (exit 2) naming the new option. Hidden
// from --help.
inline void add_renamed_option(CLI::App& app, const std::string& old_name, const std::string& replacement) {
  app.add_option_function<std::string>(old_name,
                                       [old_name, replacement](const std::string&) {
                                         throw CLI::ValidationError(old_name,
                                                                    "this option was renamed: use " + replacement);
                                       })
      ->expected(0, 1)
      ->group("");
}

inline int run_tool(CLI::App& app, const std::string& name, int argc, char** argv, const std::function<void()>& body) {
  // Beyond a file-size limit (ulimit -f) the kernel sends SIGXFSZ, which kills the
  // process before any check can run; ignored, the write fails with EFBIG and the
  // writers report it (exit 7, no file under the final name).
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << e.what() << " (see " << name << " --help)\n";
    return static_cast<int>(ErrorKind::Usage);
  }
  try {
    body();
    return 0;
  } catch (const Error& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << "\n";
    return static_cast<int>(ErrorKind::Internal);
  }
}

}  // namespace shearagg
