#pragma once
// The readers of data and state files take a path, so a fuzz input is
// written to a file first. One file per process (libFuzzer's -fork and -jobs
// run several at once), rewritten for every input and removed when the
// process ends normally; a crashed run leaves it behind in the temporary
// directory, which is harmless.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fjord::fuzz {

class InputFile {
public:
    explicit InputFile(const std::string& suffix)
        : m_path(std::filesystem::temp_directory_path() / ("fjord_fuzz_" + std::to_string(::getpid()) + "_" + suffix)) {
    }
    ~InputFile() {
        std::error_code ignored;
        std::filesystem::remove(m_path, ignored);
    }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    // Replaces the file's content with the input's bytes; the path to read.
    const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) const {
        std::ofstream out(m_path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        out.close();
        if (!out) {
            // Not a finding in the reader: the harness cannot work, so stop loudly.
            std::fprintf(stderr, "fuzz harness: cannot write %s\n", m_path.c_str());
            std::abort();
        }
        return m_path;
    }

private:
    std::filesystem::path m_path;
};

}  // namespace fjord::fuzz
