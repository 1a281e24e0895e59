#pragma once
// A tiny tmpfs for the disk-full tests: mounted on a fresh folder, unmounted at the end. Mounting
// needs root (or CAP_SYS_ADMIN); without it mounted() is false and the test skips, saying why.
#include <sys/mount.h>

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace sma::test {

struct SmallTmpfs {
    std::string dir;
    bool ok = false;
    explicit SmallTmpfs(const std::string& size) {
        char tmpl[] = "/tmp/sma-full-XXXXXX";
        if (const char* d = ::mkdtemp(tmpl)) {
            dir = d;
            ok = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
        }
    }
    ~SmallTmpfs() {
        if (ok) ::umount2(dir.c_str(), MNT_DETACH);
        if (!dir.empty()) ::rmdir(dir.c_str());
    }
    bool mounted() const { return ok; }
    SmallTmpfs(const SmallTmpfs&) = delete;
    SmallTmpfs& operator=(const SmallTmpfs&) = delete;
};

} // namespace sma::test
