// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/atomic_output.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <string>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace tomodem::cli {

namespace fs = std::filesystem;

namespace {

// The temporaries a signal must remove, in storage a signal handler may read.
struct Slot {
    volatile std::sig_atomic_t used = 0;
    bool directory = false;
    char path[PATH_MAX] = {};
};
Slot slots[64];
volatile std::sig_atomic_t defer_signal = 0;
volatile std::sig_atomic_t received_signal = 0;

int claim_slot(const fs::path& temp, bool directory) {
    const std::string s = temp.string();
    if (s.size() >= PATH_MAX)
        return -1;
    for (int i = 0; i < static_cast<int>(std::size(slots)); ++i)
        if (slots[i].used == 0) {
            std::memcpy(slots[i].path, s.c_str(), s.size() + 1);
            slots[i].directory = directory;
            slots[i].used = 1;
            return i;
        }
    return -1;
}

void release_slot(int slot) {
    if (slot >= 0)
        slots[slot].used = 0;
}

// Async-signal-safe: only unlink, rmdir and raw directory reads. Temporary directories hold
// files only (slices, snapshots).
void remove_temporary(const Slot& s) {
    if (!s.directory) {
        ::unlink(s.path);
        return;
    }
    const int fd = ::open(s.path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        alignas(dirent64) char buffer[8192];
        // Unlinking while reading may skip entries: read again until nothing is left.
        for (int pass = 0; pass < 16; ++pass) {
            bool removed = false;
            ::lseek(fd, 0, SEEK_SET);
            ssize_t n;
            while ((n = ::getdents64(fd, buffer, sizeof buffer)) > 0)
                for (ssize_t off = 0; off < n;) {
                    const auto* d = reinterpret_cast<const dirent64*>(buffer + off);
                    if (std::strcmp(d->d_name, ".") != 0 && std::strcmp(d->d_name, "..") != 0)
                        removed = ::unlinkat(fd, d->d_name, 0) == 0 || removed;
                    off += d->d_reclen;
                }
            if (!removed)
                break;
        }
        ::close(fd);
    }
    ::rmdir(s.path);
}

extern "C" void on_stop_signal(int s) {
    // Only the main thread writes outputs, and a process's signal may reach any of its threads
    // (OpenMP's, OpenVDB's): it is passed on to the main thread, so the temporaries are removed
    // while nothing is writing to them (else a slice written meanwhile stays behind).
    const pid_t pid = ::getpid();
    if (static_cast<pid_t>(::syscall(SYS_gettid)) != pid) {
        ::syscall(SYS_tgkill, pid, pid, s);
        return;
    }
    if (defer_signal != 0 && received_signal == 0) {
        received_signal = s;
        return;
    }
    for (const auto& slot : slots)
        if (slot.used != 0)
            remove_temporary(slot);
    std::signal(s, SIG_DFL);
    ::raise(s);
}

constexpr int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};

// Signals are held while an output moves into place, so it is moved entirely or not at all.
class SignalsHeld {
public:
    SignalsHeld() {
        sigset_t set;
        sigemptyset(&set);
        for (int s : stop_signals)
            sigaddset(&set, s);
        pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
    SignalsHeld(const SignalsHeld&) = delete;
    SignalsHeld& operator=(const SignalsHeld&) = delete;

private:
    sigset_t old_;
};

// Inputs and live outputs of this process, to refuse an output that would overwrite an input
// or another output.
std::vector<fs::path>& inputs() {
    static std::vector<fs::path> v;
    return v;
}
std::vector<const AtomicOutput*>& live_outputs() {
    static std::vector<const AtomicOutput*> v;
    return v;
}

std::string quoted(const fs::path& p) {
    return "'" + p.string() + "'";
}

// Creates a fresh temporary beside `final` in `dir` (never reusing a path that exists).
fs::path create_temporary(const fs::path& dir, const fs::path& final, bool directory) {
    std::string stem = final.filename().string(), ext;
    if (!directory) {
        stem = final.stem().string();
        ext = final.extension().string();
    }
    if (stem.empty() || stem == "." || stem == "..")
        stem = "output";
    // The temporary's name must fit NAME_MAX as the final one does: a long stem is shortened,
    // at a UTF-8 character boundary, never the extension format-by-extension writers read.
    constexpr std::size_t marks = 1 + 5 + 10 + 4; // ".", ".tmp-", the pid, "-<n>"
    const std::size_t room = NAME_MAX > marks + ext.size() ? NAME_MAX - marks - ext.size() : 1;
    if (stem.size() > room) {
        std::size_t cut = room;
        while (cut > 1 && (static_cast<unsigned char>(stem[cut]) & 0xC0) == 0x80)
            --cut;
        stem.resize(cut);
    }
    const std::string base = "." + stem + ".tmp-" + std::to_string(::getpid());
    for (int n = 0; n < 1000; ++n) {
        const fs::path p = dir / (base + (n == 0 ? "" : "-" + std::to_string(n)) + ext);
        if (directory ? ::mkdir(p.c_str(), 0777) == 0 : [&] {
                const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
                return fd >= 0 && ::close(fd) == 0;
            }())
            return p;
        if (errno != EEXIST)
            throw std::runtime_error("cannot create a temporary for " + quoted(final) + " in " +
                                     quoted(dir) + ": " + std::strerror(errno));
    }
    throw std::runtime_error("cannot create a temporary for " + quoted(final));
}

void require_writable_directory(const fs::path& dir, const fs::path& final) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError("cannot write " + quoted(final) + ": directory " + quoted(dir) +
                         " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError("cannot write " + quoted(final) + ": directory " + quoted(dir) +
                         " is not writable");
}

} // namespace

bool same_path(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec))
        return fs::equivalent(a, b, ec);
    return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

AtomicOutput::AtomicOutput(fs::path final_path, bool is_directory, bool force)
    : final_(std::move(final_path)), is_directory_(is_directory) {
    if (final_.empty())
        throw InputError("empty output path");
    std::error_code ec;
    target_ = final_;
    if (!target_.has_filename() && target_.has_relative_path())
        target_ = target_.parent_path(); // "slices/" names the directory "slices"
    if (fs::is_symlink(final_, ec)) {
        target_ = fs::weakly_canonical(fs::absolute(final_), ec);
        if (ec)
            throw InputError("cannot write " + quoted(final_) +
                             ": cannot follow its symbolic link (" + ec.message() + ")");
    }
    const auto status = fs::status(target_, ec);
    const bool exists = fs::exists(status);
    if (exists && !is_directory_ && !fs::is_regular_file(status))
        throw InputError("cannot write " + quoted(final_) + ": " +
                         (fs::is_directory(status)
                              ? std::string("it is a directory")
                              : std::string("it is a device, FIFO or socket, not a regular file")));
    if (exists && is_directory_ && !fs::is_directory(status))
        throw InputError("cannot write the directory " + quoted(final_) +
                         ": a file of that name exists (it is kept; choose another name)");
    for (const auto& in : inputs())
        if (same_path(in, target_))
            throw InputError("output " + quoted(final_) + " is also an input of this run");
    for (const auto* out : live_outputs())
        if (same_path(out->target_, target_))
            throw InputError(quoted(final_) + " is given for two outputs of this run");

    into_existing_ = exists && is_directory_;
    if (into_existing_) {
        if (!force && !fs::is_empty(target_, ec))
            throw InputError("the output directory " + quoted(final_) +
                             " exists and is not empty: pass --force to replace the files this "
                             "tool writes there (other files are kept), or choose a new name");
    }
    const fs::path dir = into_existing_              ? target_
                         : target_.has_parent_path() ? target_.parent_path()
                                                     : fs::path(".");
    require_writable_directory(dir, final_);
    {
        // A signal between creating the temporary and recording it would leave it behind.
        const SignalsHeld held;
        temp_ = create_temporary(dir, final_, is_directory_);
        slot_ = claim_slot(temp_, is_directory_);
    }
    live_outputs().push_back(this);
}

AtomicOutput::AtomicOutput(AtomicOutput&& other) noexcept
    : final_(std::move(other.final_)), target_(std::move(other.target_)),
      temp_(std::move(other.temp_)), is_directory_(other.is_directory_),
      into_existing_(other.into_existing_), committed_(other.committed_), slot_(other.slot_),
      is_own_name_(std::move(other.is_own_name_)) {
    other.committed_ = true;
    other.slot_ = -1;
    std::replace(live_outputs().begin(), live_outputs().end(),
                 static_cast<const AtomicOutput*>(&other), static_cast<const AtomicOutput*>(this));
}

AtomicOutput::~AtomicOutput() {
    auto& live = live_outputs();
    live.erase(std::remove(live.begin(), live.end(), this), live.end());
    if (!committed_) {
        std::error_code ec;
        fs::remove_all(temp_, ec);
    }
    release_slot(slot_);
}

void AtomicOutput::commit() {
    const SignalsHeld held;
    std::error_code ec;
    if (into_existing_) {
        // Only the files this tool wrote are replaced; every other file stays.
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(temp_))
            files.push_back(e.path().filename());
        for (const auto& f : files)
            if (fs::exists(fs::symlink_status(target_ / f, ec)) &&
                !fs::is_regular_file(fs::symlink_status(target_ / f, ec)))
                throw std::runtime_error("cannot replace " + quoted(final_ / f) +
                                         ": it is not a regular file (it is kept)");
        for (const auto& f : files) {
            fs::rename(temp_ / f, target_ / f, ec);
            if (ec)
                throw std::runtime_error("cannot move output into place as " + quoted(final_ / f) +
                                         ": " + ec.message());
        }
        fs::remove(temp_, ec);
        if (is_own_name_) {
            std::vector<fs::path> stale;
            for (const auto& e : fs::directory_iterator(target_, ec))
                if (e.is_regular_file(ec) && is_own_name_(e.path().filename().string()) &&
                    std::find(files.begin(), files.end(), e.path().filename()) == files.end())
                    stale.push_back(e.path());
            for (const auto& f : stale)
                if (!fs::remove(f, ec) && ec)
                    throw std::runtime_error("cannot remove the stale " + quoted(f) + ": " +
                                             ec.message());
        }
    } else {
        fs::rename(temp_, target_, ec);
        if (ec)
            throw std::runtime_error("cannot move output into place as " + quoted(final_) + ": " +
                                     ec.message());
    }
    committed_ = true;
    release_slot(slot_);
    slot_ = -1;
}

void note_input(const fs::path& input) {
    for (const auto* out : live_outputs())
        if (same_path(out->final_path(), input))
            throw InputError("input " + quoted(input) + " is also an output of this run");
    inputs().push_back(input);
}

void install_signal_handling() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : stop_signals)
        sigaction(s, &sa, nullptr);
    std::signal(SIGXFSZ, SIG_IGN);
}

void defer_first_signal() {
    defer_signal = 1;
}

int stop_signal() {
    return received_signal;
}

} // namespace tomodem::cli
