#include "interruption.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <thread>
#include <utility>
#include <vector>

namespace ambc::interruption {

namespace {

struct Registry {
    std::recursive_mutex mutex;
    std::vector<std::pair<unsigned long, std::function<void()>>> cleanups;
    unsigned long next_id = 1;
};

// Never destroyed: the signal thread may still use it while static
// destructors run at exit.
Registry& registry() {
    static auto* r = new Registry;
    return *r;
}

sigset_t caught_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    return set;
}

[[noreturn]] void end_by(int signal_number) {
    // The default action, unblocked in this thread only, delivered to this thread.
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    ::sigaction(signal_number, &default_action, nullptr);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, signal_number);
    ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(signal_number);
    ::_exit(128 + signal_number);  // not reached
}

void wait_for_signals() {
    const sigset_t set = caught_signals();
    int signal_number = 0;
    while (::sigwait(&set, &signal_number) != 0) {
    }
    Registry& r = registry();
    // Taken and never released: no step starts after this, and the process ends below.
    r.mutex.lock();
    for (auto it = r.cleanups.rbegin(); it != r.cleanups.rend(); ++it) {
        try {
            it->second();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "ambc: cleaning up after signal %d: %s\n", signal_number, e.what());
        } catch (...) {
        }
    }
    end_by(signal_number);
}

}  // namespace

void install() {
    static bool installed = false;
    if (installed) return;
    installed = true;
    const sigset_t set = caught_signals();
    ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(wait_for_signals).detach();
}

Cleanup::Cleanup(std::function<void()> action) {
    Registry& r = registry();
    std::lock_guard<std::recursive_mutex> lock(r.mutex);
    id_ = r.next_id++;
    r.cleanups.emplace_back(id_, std::move(action));
}

Cleanup::~Cleanup() {
    Registry& r = registry();
    std::lock_guard<std::recursive_mutex> lock(r.mutex);
    for (auto it = r.cleanups.begin(); it != r.cleanups.end(); ++it)
        if (it->first == id_) {
            r.cleanups.erase(it);
            break;
        }
}

std::unique_lock<std::recursive_mutex> hold() { return std::unique_lock<std::recursive_mutex>(registry().mutex); }

void test_point(const char* point) {
    static const char* crash = std::getenv("AMBC_TEST_CRASH_AT");
    if (crash != nullptr && std::strcmp(crash, point) == 0) ::raise(SIGKILL);
    static const char* interrupt = std::getenv("AMBC_TEST_SIGNAL_AT");
    if (interrupt != nullptr && std::strcmp(interrupt, point) == 0) {
        ::kill(::getpid(), SIGINT);
        ::sleep(30);  // the signal's cleanup ends the process long before
    }
}

}  // namespace ambc::interruption
