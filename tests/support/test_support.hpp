// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Helpers shared by the tests: scratch directories and running the tools as a user would.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::test {

/// A fresh, empty directory for the current test (under the build tree).
std::filesystem::path scratch_dir();

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

/// The whole content of a file, its bytes as they are ("" if it cannot be read).
std::string read_file(const std::filesystem::path& path);

/// Runs build/bin/<tool> with the given arguments, capturing stdout, stderr and the exit code.
CommandResult run_tool(const std::string& tool, const std::vector<std::string>& args);

/// The shell command line that runs build/bin/<tool> with `args`, every word quoted.
std::string tool_command(const std::string& tool, const std::vector<std::string>& args);

/// Runs the tool with an address-space limit of `bytes` (RLIMIT_AS, via prlimit): an allocation
/// past it fails as on a machine without the memory.
CommandResult run_tool_with_memory_limit(std::size_t bytes, const std::string& tool,
                                         const std::vector<std::string>& args);

/// Runs the tool with a file-size limit of `bytes` (RLIMIT_FSIZE, via prlimit): a write past
/// it fails as on a full disk. Keep stderr short (-q): the limit applies to it as well.
CommandResult run_tool_with_file_size_limit(std::size_t bytes, const std::string& tool,
                                            const std::vector<std::string>& args);

/// Starts the tool (stdout and stderr discarded) once per SIGINT, SIGTERM and SIGHUP, sends
/// that signal as soon as a temporary appears in `dir`, and expects the tool to die of it
/// leaving no temporaries in `dir`.
void expect_signals_leave_no_temporaries(const std::string& tool,
                                         const std::vector<std::string>& args,
                                         const std::filesystem::path& dir);

/// Runs a tool whose directory output `args(path)` names at `path` against everything that
/// may already be at that path: a non-empty directory of the user's, "." and ".." (when
/// `name_suffix` is empty, i.e. the tool takes the directory's name as given), a symbolic
/// link to the directory, a regular file; each must be refused with status 2 and left as it
/// was. Then --force must write into the user's directory and keep its other files. The
/// names used in `dir` end in `name_suffix`.
void expect_directory_output_keeps_what_is_there(
    const std::string& tool,
    const std::function<std::vector<std::string>(const std::string&)>& args,
    const std::filesystem::path& dir, const std::string& name_suffix = "");

/// Runs a shell command line (sh -c), capturing stdout, stderr and the exit code.
CommandResult run_shell(const std::string& command);

/// `s` quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

/// The path of program `name` on PATH, or "" when it is not installed (peer codes and tools
/// whose tests skip, saying so, without them).
std::string find_program(const std::string& name);

/// Whether `file` is well-formed XML (an SVG, a VTK XML file): "" if so, else the parser's
/// message. Python's expat parser, an independent reader (python3 comes with python3-h5py).
std::string xml_error(const std::filesystem::path& file);

/// Files in `dir` whose names mark them as unfinished temporaries (".name.tmp-PID.ext").
std::vector<std::string> leftover_temporaries(const std::filesystem::path& dir);

/// The body rows of the first Markdown table after the first line of docs/formats.md that
/// contains `marker` (a heading or a paragraph), split into cells with surrounding blanks
/// removed (backticks kept).
std::vector<std::vector<std::string>> formats_doc_table(const std::string& marker);

/// The source tree, for shipped inputs such as sample_data/.
inline std::filesystem::path source_dir() {
    return TOMODEM_SOURCE_DIR;
}

} // namespace tomodem::test
