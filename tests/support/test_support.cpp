// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_support.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace tomodem::test {

namespace fs = std::filesystem;

fs::path scratch_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
    for (char& c : name)
        if (c == '/')
            c = '_';
    const fs::path dir = fs::current_path() / "scratch" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::vector<std::string>> formats_doc_table(const std::string& marker) {
    std::ifstream in(source_dir() / "docs" / "formats.md");
    std::string line;
    bool found = false, in_table = false;
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
        if (!found) {
            found = line.find(marker) != std::string::npos;
            continue;
        }
        if (line.rfind("|", 0) != 0) {
            if (in_table)
                break;
            continue;
        }
        if (line.find("---") != std::string::npos) {
            in_table = true;
            continue;
        }
        if (!in_table)
            continue; // the header row
        std::vector<std::string> cells;
        std::stringstream ss(line.substr(1));
        std::string cell;
        while (std::getline(ss, cell, '|')) {
            const auto first = cell.find_first_not_of(" \t");
            cells.push_back(first == std::string::npos
                                ? std::string()
                                : cell.substr(first, cell.find_last_not_of(" \t") - first + 1));
        }
        rows.push_back(cells);
    }
    return rows;
}

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string xml_error(const fs::path& file) {
    const auto r = run_shell("python3 -c 'import sys, xml.etree.ElementTree as E; "
                             "E.parse(sys.argv[1])' " +
                             shell_quote(file.string()) + " 2>&1");
    return r.exit_code == 0 ? "" : "not well-formed XML: " + r.out;
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string tool_command(const std::string& tool, const std::vector<std::string>& args) {
    std::string cmd = shell_quote(std::string(TOMODEM_BIN_DIR) + "/" + tool);
    for (const auto& a : args)
        cmd += " " + shell_quote(a);
    return cmd;
}

CommandResult run_tool(const std::string& tool, const std::vector<std::string>& args) {
    return run_shell(tool_command(tool, args));
}

CommandResult run_tool_with_memory_limit(std::size_t bytes, const std::string& tool,
                                         const std::vector<std::string>& args) {
    return run_shell("prlimit --as=" + std::to_string(bytes) + " " + tool_command(tool, args));
}

CommandResult run_tool_with_file_size_limit(std::size_t bytes, const std::string& tool,
                                            const std::vector<std::string>& args) {
    return run_shell("prlimit --fsize=" + std::to_string(bytes) + " " + tool_command(tool, args));
}

void expect_signals_leave_no_temporaries(const std::string& tool,
                                         const std::vector<std::string>& args,
                                         const fs::path& dir) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const std::string bin = std::string(TOMODEM_BIN_DIR) + "/" + tool;
            std::vector<char*> argv = {const_cast<char*>(bin.c_str())};
            for (const auto& a : args)
                argv.push_back(const_cast<char*>(a.c_str()));
            argv.push_back(nullptr);
            const int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, STDOUT_FILENO);
            ::dup2(null, STDERR_FILENO);
            ::execv(bin.c_str(), argv.data());
            ::_exit(127);
        }
        int status = 0;
        bool started = false;
        for (int i = 0; i < 60000 && !started; ++i) {
            started = !leftover_temporaries(dir).empty();
            if (!started && ::waitpid(pid, &status, WNOHANG) == pid)
                break;
            if (!started)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        ASSERT_TRUE(started) << tool << " ended before writing anything, status " << status;
        ::kill(pid, sig);
        ::waitpid(pid, &status, 0);
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig)
            << tool << " after signal " << sig << ": status " << status;
        EXPECT_TRUE(leftover_temporaries(dir).empty()) << tool << " after signal " << sig;
    }
}

void expect_directory_output_keeps_what_is_there(
    const std::string& tool,
    const std::function<std::vector<std::string>(const std::string&)>& args, const fs::path& dir,
    const std::string& name_suffix) {
    const auto refused = [&](const CommandResult& r, const std::string& why) {
        EXPECT_EQ(r.exit_code, 2) << tool << ": " << r.err;
        EXPECT_NE(r.err.find(why), std::string::npos) << tool << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    };
    const auto no_temporaries = [](const fs::path& d) {
        EXPECT_TRUE(leftover_temporaries(d).empty()) << d;
    };
    const std::string not_empty = "exists and is not empty: pass --force";

    const fs::path mine = dir / ("mine" + name_suffix);
    fs::create_directories(mine);
    std::ofstream(mine / "notes.txt") << "keep";
    refused(run_tool(tool, args(mine.string())), not_empty);
    EXPECT_EQ(read_file(mine / "notes.txt"), "keep");
    EXPECT_EQ(std::distance(fs::directory_iterator(mine), fs::directory_iterator()), 1);

    if (name_suffix.empty()) {
        fs::create_directories(dir / "cwd" / "sub");
        std::ofstream(dir / "cwd" / "b.txt") << "b";
        std::ofstream(dir / "cwd" / "sub" / "a.txt") << "a";
        for (const char* out : {".", ".."}) {
            const auto r = run_shell("cd " + shell_quote((dir / "cwd" / "sub").string()) + " && " +
                                     tool_command(tool, args(out)));
            refused(r, not_empty);
            EXPECT_EQ(read_file(dir / "cwd" / "b.txt"), "b") << out;
            EXPECT_EQ(read_file(dir / "cwd" / "sub" / "a.txt"), "a") << out;
            no_temporaries(dir / "cwd");
            no_temporaries(dir / "cwd" / "sub");
        }
    }

    const fs::path link = dir / ("link" + name_suffix);
    fs::create_directory_symlink(mine.filename(), link);
    refused(run_tool(tool, args(link.string())), not_empty);
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(read_file(mine / "notes.txt"), "keep");

    const fs::path file = dir / ("file" + name_suffix);
    std::ofstream(file) << "keep";
    for (bool force : {false, true}) {
        auto a = args(file.string());
        if (force)
            a.push_back("--force");
        refused(run_tool(tool, a), "a file of that name exists");
        EXPECT_EQ(read_file(file), "keep");
    }

    auto a = args(mine.string());
    a.push_back("--force");
    const auto r = run_tool(tool, a);
    EXPECT_EQ(r.exit_code, 0) << tool << ": " << r.err;
    EXPECT_EQ(read_file(mine / "notes.txt"), "keep");
    EXPECT_GT(std::distance(fs::directory_iterator(mine), fs::directory_iterator()), 1);
    no_temporaries(dir);
    no_temporaries(mine);
}

CommandResult run_shell(const std::string& command) {
    static int counter = 0;
    const fs::path base = fs::temp_directory_path() / ("tomodem-cmd-" + std::to_string(::getpid()) +
                                                       "-" + std::to_string(counter++));
    const std::string cmd = "{ " + command + "; } >" + shell_quote(base.string() + ".out") + " 2>" +
                            shell_quote(base.string() + ".err") + " </dev/null";
    const int status = std::system(cmd.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_file(base.string() + ".out");
    r.err = read_file(base.string() + ".err");
    fs::remove(base.string() + ".out");
    fs::remove(base.string() + ".err");
    return r;
}

std::string find_program(const std::string& name) {
    const auto r = run_shell("command -v " + shell_quote(name));
    return r.exit_code == 0 ? r.out.substr(0, r.out.find('\n')) : "";
}

std::vector<std::string> leftover_temporaries(const fs::path& dir) {
    std::vector<std::string> out;
    if (!fs::is_directory(dir))
        return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.find(".tmp-") != std::string::npos)
            out.push_back(name);
    }
    return out;
}

} // namespace tomodem::test
