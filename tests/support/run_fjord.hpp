#pragma once
// Runs the fjord program (FJORD_EXE, set by tests/CMakeLists.txt) with
// arguments, for the tests of its command line.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

namespace fjord::testing {

struct Outcome {
    int exit_code;
    std::string output;  // stdout, and stderr unless stdout_only
};

inline Outcome run_fjord(const std::string& args, bool stdout_only = false) {
    const std::string cmd = std::string(FJORD_EXE) + " " + args + (stdout_only ? " 2>/dev/null" : " 2>&1");
    FILE* pipe = ::popen(cmd.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, pipe)) out += buf;
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace fjord::testing
