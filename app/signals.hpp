#pragma once
// fjord run's signals as run-loop requests (coupling/run.hpp, Request):
// SIGUSR1 writes a checkpoint and goes on; SIGTERM and SIGINT write one and
// stop (exit status 75, main.cpp); a second SIGTERM or SIGINT before the
// checkpoint is written ends the process at once (status 128 + signal),
// keeping the previous checkpoint.
//
// No signal handler and no global flag: the signals are blocked in every
// thread (the watcher is made before any other thread, so OpenMP's threads
// inherit the mask) and one thread takes them with sigtimedwait and keeps
// them in this object, which the run loop polls after each pass.
#include <signal.h>

#include <atomic>
#include <thread>

#include "coupling/run.hpp"

namespace fjord::app {

class SignalWatcher {
public:
    SignalWatcher();
    ~SignalWatcher();  // stops the thread and restores the signal mask
    SignalWatcher(const SignalWatcher&) = delete;
    SignalWatcher& operator=(const SignalWatcher&) = delete;

    // The pending request, cleared by taking it (a stop outranks a checkpoint).
    coupling::Request take();

private:
    void watch();

    sigset_t m_signals{}, m_previous{};
    std::atomic<int> m_checkpoint{0}, m_stop{0};  // signals received and not yet taken
    std::atomic<bool> m_done{false};
    std::thread m_thread;
};

}  // namespace fjord::app
