#pragma once
// Child processes for the local runner (ARCHITECTURE rule 9: every handle a
// move-only RAII object, every C call checked in one place). A member runs
// as `program arg...` through posix_spawn, never through a shell, so no
// argument is ever re-parsed.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fjord::ensemble {

// An open file descriptor, closed by the destructor.
class FileDescriptor {
public:
    FileDescriptor() = default;
    explicit FileDescriptor(int fd) : m_fd(fd) {}
    ~FileDescriptor();
    FileDescriptor(FileDescriptor&& other) noexcept;
    FileDescriptor& operator=(FileDescriptor&& other) noexcept;
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return m_fd; }

private:
    int m_fd = -1;
};

// The file opened for appending (created if absent), close-on-exec.
// std::runtime_error naming the file and errno's text on failure.
FileDescriptor open_for_append(const std::filesystem::path& file);

// How a child ended: its exit status, or 128 + the signal that killed it
// (as a shell reports it).
struct ExitStatus {
    int code = 0;
    bool signalled = false;
    int signal = 0;
    std::string text() const;  // "exit status 3", "killed by signal 9 (Killed)"
};

// A running child. Its stdin is /dev/null, stdout and stderr go to the
// given descriptor. It runs in a process group of its own, so a terminal's
// Ctrl-C reaches the sweep alone, which passes one SIGTERM on (a second
// would make fjord run stop at once without its checkpoint); its signal
// mask and dispositions are reset (the sweep blocks SIGTERM, SIGINT and
// SIGUSR1 in its signal watcher). The destructor of a child still running
// (an exception in the sweep) sends it SIGTERM, so it checkpoints and
// stops, and waits for it: no child outlives its owner unnoticed, none is
// left a zombie.
class ChildProcess {
public:
    ChildProcess(const std::filesystem::path& program, const std::vector<std::string>& args, int output_fd);
    ~ChildProcess();
    ChildProcess(ChildProcess&& other) noexcept;
    ChildProcess& operator=(ChildProcess&&) = delete;
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    pid_t pid() const { return m_pid; }
    // The exit status once the child has ended (reaped then), else nullopt.
    std::optional<ExitStatus> poll();
    ExitStatus wait();
    // SIGTERM to the child (fjord run: a checkpoint, then exit status 75).
    void terminate();

private:
    pid_t m_pid = -1;
    std::optional<ExitStatus> m_status;
};

// The program running this process, to run members with: /proc/self/exe,
// the very binary even if its file is rebuilt during a sweep (a member of
// another version could not resume a checkpoint of this one).
std::filesystem::path running_program();

}  // namespace fjord::ensemble
