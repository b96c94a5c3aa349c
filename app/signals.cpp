#include "app/signals.hpp"

#include <pthread.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace fjord::app {

SignalWatcher::SignalWatcher() {
    sigemptyset(&m_signals);
    for (const int s : {SIGTERM, SIGINT, SIGUSR1}) sigaddset(&m_signals, s);
    pthread_sigmask(SIG_BLOCK, &m_signals, &m_previous);
    m_thread = std::thread([this] { watch(); });
}

SignalWatcher::~SignalWatcher() {
    m_done = true;
    m_thread.join();
    pthread_sigmask(SIG_SETMASK, &m_previous, nullptr);
}

void SignalWatcher::watch() {
    // Wakes every 100 ms to see whether the run is over.
    const timespec wait{0, 100'000'000};
    while (!m_done) {
        const int s = sigtimedwait(&m_signals, nullptr, &wait);
        if (s < 0) continue;  // EAGAIN (no signal) or EINTR
        if (s == SIGUSR1) {
            std::fprintf(stderr, "fjord: SIGUSR1: a checkpoint after this pass\n");
            m_checkpoint = 1;
            continue;
        }
        if (m_stop.exchange(1) != 0) {
            std::fprintf(stderr, "fjord: second stop signal: exiting now; the last checkpoint is kept\n");
            std::_Exit(128 + s);
        }
        std::fprintf(stderr, "fjord: %s: a checkpoint after this pass, then stop\n", s == SIGTERM ? "SIGTERM" : "SIGINT");
    }
}

coupling::Request SignalWatcher::take() {
    if (m_stop.load() != 0) return coupling::Request::checkpoint_and_stop;  // stays set: a stop is final
    if (m_checkpoint.exchange(0) != 0) return coupling::Request::checkpoint;
    return coupling::Request::none;
}

}  // namespace fjord::app
