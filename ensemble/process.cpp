#include "ensemble/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace fjord::ensemble {
namespace {

[[noreturn]] void fail(const std::string& call, int error) {
    throw std::runtime_error(call + " failed: " + std::strerror(error));
}

// posix_spawn's two option objects, destroyed however spawning ends.
class SpawnFileActions {
public:
    SpawnFileActions() {
        if (const int e = posix_spawn_file_actions_init(&m_actions)) fail("posix_spawn_file_actions_init", e);
    }
    ~SpawnFileActions() { posix_spawn_file_actions_destroy(&m_actions); }
    SpawnFileActions(const SpawnFileActions&) = delete;
    SpawnFileActions& operator=(const SpawnFileActions&) = delete;
    posix_spawn_file_actions_t* get() { return &m_actions; }

private:
    posix_spawn_file_actions_t m_actions{};
};

class SpawnAttributes {
public:
    SpawnAttributes() {
        if (const int e = posix_spawnattr_init(&m_attr)) fail("posix_spawnattr_init", e);
    }
    ~SpawnAttributes() { posix_spawnattr_destroy(&m_attr); }
    SpawnAttributes(const SpawnAttributes&) = delete;
    SpawnAttributes& operator=(const SpawnAttributes&) = delete;
    posix_spawnattr_t* get() { return &m_attr; }

private:
    posix_spawnattr_t m_attr{};
};

void check(int error, const char* call) {
    if (error != 0) fail(call, error);
}

ExitStatus status_of(int raw) {
    ExitStatus s;
    if (WIFSIGNALED(raw)) {
        s.signalled = true;
        s.signal = WTERMSIG(raw);
        s.code = 128 + s.signal;
    } else {
        s.code = WEXITSTATUS(raw);
    }
    return s;
}

}  // namespace

FileDescriptor::~FileDescriptor() {
    if (m_fd >= 0) ::close(m_fd);
}
FileDescriptor::FileDescriptor(FileDescriptor&& other) noexcept : m_fd(std::exchange(other.m_fd, -1)) {}
FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
    if (this != &other) {
        if (m_fd >= 0) ::close(m_fd);
        m_fd = std::exchange(other.m_fd, -1);
    }
    return *this;
}

FileDescriptor open_for_append(const std::filesystem::path& file) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) fail(std::string("open ") + file.string(), errno);
    return FileDescriptor(fd);
}

std::string ExitStatus::text() const {
    if (signalled) return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return std::string("exit status ") + std::to_string(code);
}

ChildProcess::ChildProcess(const std::filesystem::path& program, const std::vector<std::string>& args, int output_fd) {
    std::vector<std::string> argv_text;
    argv_text.push_back(program.string());
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);

    SpawnFileActions actions;
    check(posix_spawn_file_actions_addopen(actions.get(), STDIN_FILENO, "/dev/null", O_RDONLY, 0),
          "posix_spawn_file_actions_addopen");
    check(posix_spawn_file_actions_adddup2(actions.get(), output_fd, STDOUT_FILENO), "posix_spawn_file_actions_adddup2");
    check(posix_spawn_file_actions_adddup2(actions.get(), output_fd, STDERR_FILENO), "posix_spawn_file_actions_adddup2");

    SpawnAttributes attr;
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (const int s : {SIGTERM, SIGINT, SIGUSR1, SIGPIPE}) sigaddset(&defaults, s);
    check(posix_spawnattr_setsigmask(attr.get(), &none), "posix_spawnattr_setsigmask");
    check(posix_spawnattr_setsigdefault(attr.get(), &defaults), "posix_spawnattr_setsigdefault");
    check(posix_spawnattr_setpgroup(attr.get(), 0), "posix_spawnattr_setpgroup");
    check(posix_spawnattr_setflags(attr.get(), POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP),
          "posix_spawnattr_setflags");
    pid_t pid = -1;
    if (const int e = posix_spawn(&pid, program.c_str(), actions.get(), attr.get(), argv.data(), environ))
        fail(std::string("posix_spawn ") + program.string(), e);
    m_pid = pid;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : m_pid(std::exchange(other.m_pid, -1)), m_status(std::move(other.m_status)) {}

ChildProcess::~ChildProcess() {
    if (m_pid < 0 || m_status) return;
    ::kill(m_pid, SIGTERM);
    int raw = 0;
    while (::waitpid(m_pid, &raw, 0) < 0 && errno == EINTR) {
    }
}

std::optional<ExitStatus> ChildProcess::poll() {
    if (m_status || m_pid < 0) return m_status;
    int raw = 0;
    const pid_t r = ::waitpid(m_pid, &raw, WNOHANG);
    if (r < 0 && errno != EINTR) fail("waitpid", errno);
    if (r == m_pid) m_status = status_of(raw);
    return m_status;
}

ExitStatus ChildProcess::wait() {
    while (!m_status) {
        int raw = 0;
        const pid_t r = ::waitpid(m_pid, &raw, 0);
        if (r == m_pid) m_status = status_of(raw);
        else if (r < 0 && errno != EINTR) fail("waitpid", errno);
    }
    return *m_status;
}

void ChildProcess::terminate() {
    if (m_pid >= 0 && !m_status) ::kill(m_pid, SIGTERM);
}

std::filesystem::path running_program() { return "/proc/self/exe"; }

}  // namespace fjord::ensemble
