#pragma once
// A pseudo-terminal for a simulated serial device: the device's end (ours) and the line's end,
// raw until a driver opening the line's path configures it.
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace nbv::drivers {

struct Pty {
    int device = -1;  ///< the simulated device reads and writes here
    int line = -1;    ///< held open to read the line's speed (line_baud)
    std::string path; ///< what a driver opens

    /// Throws std::runtime_error naming `who` where no pty can be made.
    static Pty open(const char* who) {
        Pty p;
        char name[128] = {};
        if (::openpty(&p.device, &p.line, name, nullptr, nullptr) != 0) {
            throw std::runtime_error(std::string(who) + ": no pseudo-terminal: " + std::strerror(errno));
        }
        p.path = name;
        termios t{};
        ::tcgetattr(p.line, &t);
        ::cfmakeraw(&t);  // no echo of what the device sends
        ::tcsetattr(p.line, TCSANOW, &t);
        // A device never waits for its reader: what does not fit the line's buffer is lost.
        ::fcntl(p.device, F_SETFL, ::fcntl(p.device, F_GETFL) | O_NONBLOCK);
        return p;
    }
    void close() {
        if (device >= 0) ::close(device), device = -1;
        if (line >= 0) ::close(line), line = -1;
    }
};

}  // namespace nbv::drivers
