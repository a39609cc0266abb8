// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/tool.hpp"

#include "cli/atomic_output.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "core/version.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>

namespace tomodem::cli {

void Run::add_input(const std::string& path) {
    note_input(path);
    provenance_.add_input(path);
}

void Run::add_input_it_replaces(const std::string& path) {
    provenance_.add_input(path);
}

void Run::log(const std::string& line) const {
    if (!log_)
        return;
    // Flushed per line: the log is there to be followed (tail -f) while a long run goes on.
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(log_.get(), "[%s] %s\n", format_duration(t).c_str(), line.c_str());
    std::fflush(log_.get());
}

void Run::info(const std::string& message) const {
    if (!quiet_)
        std::fprintf(stderr, "%s: %s\n", tool_.c_str(), message.c_str());
    log(message);
}

void Run::warn(const std::string& message) {
    std::fprintf(stderr, "%s: warning: %s\n", tool_.c_str(), message.c_str());
    log("warning: " + message);
    report_["warnings"].push_back(message);
}

Tool::Tool(std::string name, std::string summary) : name_(std::move(name)), app_(summary, name_) {
    install_signal_handling();
    // The GNU layout, which help2man reads: "program (package) version" first.
    app_.set_version_flag("--version",
                          name_ + " (tomodem) " + semantic_version() + "\ngit " + git_describe() +
                              "\nLicence GPL-3.0-or-later: GNU GPL version 3 or later "
                              "<https://gnu.org/licenses/gpl.html>.\nThis is free software: you "
                              "are free to change and redistribute it. There is NO WARRANTY, to "
                              "the extent permitted by law.");
    app_.add_flag("-q,--quiet", quiet_, "No progress or information lines on stderr");
    app_.add_option("--report", report_path_, "Write the figures this run computed as JSON");
    app_.add_option("--log", log_path_,
                    "Also write the information lines (with --quiet too) and warnings to FILE, "
                    "each with the time since the start, as they come");
    app_.get_formatter()->column_width(34);
}

void Tool::add_force_flag(bool& force) {
    app_.add_flag("--force", force,
                  "Write into an existing non-empty output directory, replacing only the files "
                  "this tool writes (other files are kept)");
}

namespace {

int fail(const std::string& tool, const std::string& message, int status) {
    // One line, whatever the message carried.
    std::string line = message;
    for (char& c : line)
        if (c == '\n' || c == '\r')
            c = ' ';
    std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), line.c_str());
    return status;
}

constexpr const char* log_header = "# tomodem log of ";

// The log is followed while the run goes on, so it is written in place, not renamed at the
// end; it therefore replaces only an earlier log, never a file it did not make.
std::shared_ptr<std::FILE> open_log(const std::string& path, const std::string& tool) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (fs::exists(status)) {
        std::ifstream in(path);
        std::string first;
        if (!fs::is_regular_file(status) || !std::getline(in, first) ||
            first.rfind(log_header, 0) != 0)
            throw InputError("--log '" + path +
                             "' exists and is not a tomodem log; it is not overwritten");
    }
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        throw InputError("--log '" + path + "' cannot be written");
    std::shared_ptr<std::FILE> log(f, [](std::FILE* file) { std::fclose(file); });
    std::fprintf(log.get(), "%s%s %s\n", log_header, tool.c_str(), git_describe());
    return log;
}

} // namespace

int Tool::run(int argc, char** argv, const std::function<void(Run&)>& body) {
    try {
        app_.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app_.help();
        return exit_ok;
    } catch (const CLI::CallForAllHelp&) {
        std::cout << app_.help("", CLI::AppFormatMode::All);
        return exit_ok;
    } catch (const CLI::CallForVersion&) {
        std::cout << app_.version() << '\n';
        return exit_ok;
    } catch (const CLI::ParseError& e) {
        return fail(name_, std::string(e.what()) + " (see " + name_ + " --help)", exit_bad_input);
    }

    try {
        std::optional<AtomicOutput> report_file;
        if (!report_path_.empty())
            report_file.emplace(report_path_);
        Run run(name_, quiet_, provenance::Provenance::capture(name_, argc, argv),
                log_path_.empty() ? nullptr : open_log(log_path_, name_));
        body(run);
        if (report_file) {
            nlohmann::json out = {{"tool", name_}, {"provenance", run.provenance().to_json()}};
            out.update(run.report());
            {
                std::ofstream f(report_file->temp_path());
                f << out.dump(2) << '\n';
                finish_output(f, report_path_);
            }
            report_file->commit();
        }
        return exit_ok;
    } catch (const InputError& e) {
        return fail(name_, e.what(), exit_bad_input);
    } catch (const std::bad_alloc&) {
        return fail(name_,
                    "out of memory: this run needs more memory than the machine (or its limit) "
                    "gives; use smaller inputs or options (a region of the scan, fewer spheres)",
                    exit_failed);
    } catch (const std::exception& e) {
        return fail(name_, e.what(), exit_failed);
    } catch (...) {
        return fail(name_, "unknown failure", exit_failed);
    }
}

} // namespace tomodem::cli
