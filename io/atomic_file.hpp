#pragma once
// A file that appears whole or not at all: its text goes to a temporary
// created exclusively beside the target ("<name>.tmp-XXXXXX": never an
// existing file, never through a symlink), is synced and closed, then
// renamed over the target. On failure the temporary is removed and the
// target is as it was.
#include <filesystem>
#include <string>

namespace fjord::io {

class AtomicFile {
public:
    // what: names the file in errors ("LIGGGHTS data file"). Throws
    // fjord::InputError "<what> '<target>': <cause>" if the temporary cannot be made.
    AtomicFile(const std::filesystem::path& target, std::string what);
    ~AtomicFile();  // removes the temporary unless published
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    int fd() const { return m_fd; }
    // Writes all of text to the temporary (retrying short writes).
    void write(const std::string& text);
    // Syncs, closes and renames over the target; the temporary is gone after it.
    void publish();
    [[noreturn]] void fail(const std::string& cause) const;

private:
    std::filesystem::path m_target, m_path;
    std::string m_what;
    int m_fd = -1;
};

// fjord::InputError naming the path and the fix if it exists (a file, a
// directory or a link, even a dangling one): where a run is about to create
// a file exclusively (a result's or a state's .partial), it is refused
// before any work instead of after it.
void require_new_file(const std::filesystem::path& path);

// The whole of text as the file at target, through an AtomicFile.
void write_file_atomically(const std::filesystem::path& target, const std::string& text, const std::string& what);

}  // namespace fjord::io
