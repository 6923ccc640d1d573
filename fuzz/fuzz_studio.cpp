// libFuzzer target: the bytes are one HTTP request (request line, headers, body) handed to the
// studio's routes in-process (studio/http_routes.h): cpp-httplib parses it as it parses a socket's
// bytes, and the routes answer for a fresh session in a temporary folder. Video jobs start
// /bin/true, not julia4d; views render at 8x8 (fuzz::tiny). Writes only inside that folder.

#include <cstdlib>
#include <filesystem>
#include <httplib.h>
#include <string>

#include "fuzz_common.h"
#include "studio/http_routes.h"
#include "studio/session.h"

namespace {

/// The request's bytes as a connection's input; the answer goes nowhere.
class BytesStream : public httplib::Stream {
  public:
    BytesStream(const uint8_t* data, size_t size) : m_data(reinterpret_cast<const char*>(data)), m_size(size) {}
    bool is_readable() const override { return true; }
    bool is_writable() const override { return true; }
    ssize_t read(char* ptr, size_t size) override {
        size_t n = std::min(size, m_size - m_pos);
        std::copy_n(m_data + m_pos, n, ptr);
        m_pos += n;
        return ssize_t(n);
    }
    ssize_t write(const char*, size_t size) override { return ssize_t(size); }
    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 50000;
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 8080;
    }
    socket_t socket() const override { return INVALID_SOCKET; }

  private:
    const char* m_data;
    size_t m_size, m_pos = 0;
};

/// cpp-httplib's own request processing (protected), fed from memory.
class InProcessServer : public httplib::Server {
  public:
    void handle(httplib::Stream& s) {
        bool closed = false;
        process_request(s, true, closed, nullptr);
    }
};

const std::filesystem::path& folder() {
    static const std::filesystem::path dir = [] {
        char t[] = "/tmp/julia4d-fuzz-studio-XXXXXX";
        if (!::mkdtemp(t)) std::abort();
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(folder(), ec);
        });
        return std::filesystem::path(t);
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace j4d;
    studio::Session session(folder(), "", "/bin/true", 1);
    session.limitView = [](const Scene& s) { return fuzz::tiny(s); };
    InProcessServer svr;
    studio::addStudioRoutes(svr, session, studio::Access{"fuzztoken", "127.0.0.1", 8080});
    BytesStream in(data, size);
    svr.handle(in);
    return 0;
}
