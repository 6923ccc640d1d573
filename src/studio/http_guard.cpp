#include "studio/http_guard.h"

#include <arpa/inet.h>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <algorithm>
#include <deque>
#include <fcntl.h>
#include <map>
#include <mutex>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <string>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace j4d::studio {

namespace {

using Clock = std::chrono::steady_clock;

struct Conn {
    int fd = -1;
    std::string peer;
    std::string buf;         // bytes read and not yet answered
    size_t requestBytes = 0;  // > 0: buf begins with a whole request of this many bytes
    bool started = false;     // a byte of the current request has come
    bool draining = false;    // answered a refusal: what still comes is read and dropped
    bool continued = false;   // sent "100 Continue" for the current request
    Clock::time_point deadline;
};

std::string addressOf(const sockaddr_storage& a, int* port) {
    char text[INET6_ADDRSTRLEN] = "";
    if (a.ss_family == AF_INET) {
        auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
        ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
        if (port) *port = ntohs(v4->sin_port);
    } else if (a.ss_family == AF_INET6) {
        auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
        ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
        if (port) *port = ntohs(v6->sin6_port);
    }
    return text;
}

std::string peerOf(int fd, int* port = nullptr) {
    sockaddr_storage a{};
    socklen_t n = sizeof a;
    if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "";
    return addressOf(a, port);
}

std::string localOf(int fd, int* port = nullptr) {
    sockaddr_storage a{};
    socklen_t n = sizeof a;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "";
    return addressOf(a, port);
}

/// A refusal the loop writes itself; the socket's send buffer takes it whole.
void sendRefusal(int fd, int status, const char* reason, const std::string& why) {
    std::string body = why + "\n";
    std::string r = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                    "\r\nContent-Type: text/plain\r\nConnection: close\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\n\r\n" + body;
    (void)::send(fd, r.data(), r.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
}

std::string lowerAscii(std::string s) {
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    return s;
}

/// The request at the front of buf: 0 while incomplete, its length once whole, or a refusal.
struct Verdict {
    size_t bytes = 0;
    int status = 0;
    const char* reason = "";
    std::string why;
    bool expectsContinue = false;  // Expect: 100-continue, its body still to come
};

Verdict judge(const std::string& buf, const ConnectionLimits& lim) {
    Verdict v;
    size_t headEnd = buf.find("\r\n\r\n");
    if (headEnd == std::string::npos || headEnd + 4 > lim.maxHeadBytes) {
        if (headEnd != std::string::npos || buf.size() > lim.maxHeadBytes)
            v = {0, 431, "Request Header Fields Too Large",
                 "refused: the request's headers are larger than " + std::to_string(lim.maxHeadBytes >> 10) + " KiB"};
        return v;
    }
    size_t body = 0;
    for (size_t at = buf.find("\r\n") + 2; at < headEnd + 2;) {
        size_t end = buf.find("\r\n", at);
        std::string line = buf.substr(at, end - at);
        at = end + 2;
        size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = lowerAscii(line.substr(0, colon));
        std::string value = line.substr(colon + 1);
        while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.erase(0, 1);
        while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.pop_back();
        if (name == "expect" && lowerAscii(value) == "100-continue") v.expectsContinue = true;
        if (name == "transfer-encoding")
            return {0, 411, "Length Required", "refused: send the body with a Content-Length"};
        if (name == "content-length") {
            if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
                return {0, 400, "Bad Request", "refused: a malformed Content-Length"};
            body = value.size() > 18 ? SIZE_MAX : size_t(std::stoull(value));
            if (body > lim.maxBodyBytes)
                return {0, 413, "Payload Too Large",
                        "refused: the body is larger than " + std::to_string(lim.maxBodyBytes >> 10) + " KiB"};
        }
    }
    if (buf.size() >= headEnd + 4 + body) v.bytes = headEnd + 4 + body, v.expectsContinue = false;
    return v;
}

/// One whole request from memory, the answer straight to the socket (cpp-httplib's Stream).
class RequestStream : public httplib::Stream {
  public:
    RequestStream(int fd, const std::string& bytes, size_t size, int writeMs)
        : m_fd(fd), m_bytes(bytes), m_size(size), m_writeMs(writeMs) {}
    bool is_readable() const override { return m_pos < m_size; }
    bool is_writable() const override {
        pollfd p{m_fd, POLLOUT, 0};
        return ::poll(&p, 1, m_writeMs) > 0 && !(p.revents & (POLLERR | POLLHUP | POLLNVAL));
    }
    ssize_t read(char* ptr, size_t size) override {
        size_t n = std::min(size, m_size - m_pos);
        std::copy_n(m_bytes.data() + m_pos, n, ptr);
        m_pos += n;
        return ssize_t(n);
    }
    ssize_t write(const char* ptr, size_t size) override {
        if (!is_writable()) return -1;
        for (;;) {
            ssize_t n = ::send(m_fd, ptr, size, MSG_NOSIGNAL);
            if (n >= 0 || errno != EINTR) return n;
        }
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = peerOf(m_fd, &port); }
    void get_local_ip_and_port(std::string& ip, int& port) const override { ip = localOf(m_fd, &port); }
    socket_t socket() const override { return m_fd; }

  private:
    int m_fd;
    const std::string& m_bytes;
    size_t m_size, m_pos = 0;
    int m_writeMs;
};

class InlineQueue : public httplib::TaskQueue {
  public:
    void enqueue(std::function<void()> fn) override { fn(); }
    void shutdown() override {}
};

}  // namespace

struct GuardedServer::Impl {
    GuardedServer& server;
    ConnectionLimits lim;
    int wake[2] = {-1, -1};

    /// A worker thread; an idle one waits on its own condition for a connection, a lingering one
    /// on the connection it answered and on `preempt` (an eventfd).
    struct Worker {
        std::condition_variable wake;
        std::unique_ptr<Conn> job;
        std::thread thread;
        int preempt = -1;
    };

    std::mutex mutex;  // guards everything below
    bool stopping = false;
    // The most recently idle worker takes the next request: a page's requests one after another
    // keep landing on one warm thread (a cold one spent ~20 ms more on its first render).
    std::vector<Worker*> idle;
    std::vector<Worker*> lingering;  // waiting on the connection they answered
    std::map<std::string, int> perPeer;
    int open = 0;
    std::vector<std::unique_ptr<Conn>> incoming;  // to the loop
    std::deque<std::unique_ptr<Conn>> ready;      // to the workers, when none is idle

    std::thread loop;
    std::vector<std::unique_ptr<Worker>> workers;

    Impl(GuardedServer& s, ConnectionLimits l) : server(s), lim(l) {
        if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2 failed");
        loop = std::thread([this] { pollLoop(); });
        for (int i = 0; i < lim.workers; ++i) {
            Worker* w = workers.emplace_back(std::make_unique<Worker>()).get();
            w->preempt = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
            if (w->preempt < 0) throw std::runtime_error("eventfd failed");
            w->thread = std::thread([this, w] { work(*w); });
        }
    }

    void poke() {
        char c = 1;
        (void)!::write(wake[1], &c, 1);
    }

    void close(std::unique_ptr<Conn> c) {
        ::shutdown(c->fd, SHUT_RDWR);
        ::close(c->fd);
        std::lock_guard lock(mutex);
        if (--perPeer[c->peer] == 0) perPeer.erase(c->peer);
        --open;
    }

    void refuse(Conn& c, const Verdict& v) {
        sendRefusal(c.fd, v.status, v.reason, v.why);
        // Read on a little and drop it, so the client sees the answer and not a reset.
        ::shutdown(c.fd, SHUT_WR);
        c.draining = true;
        c.buf.clear();
        c.deadline = Clock::now() + std::chrono::milliseconds(2000);
    }

    /// One read from c's socket: Gone where the peer closed or failed, Grew where bytes were kept
    /// (none are while the connection drains a refusal), else Nothing.
    enum class Read { Nothing, Grew, Gone };
    static Read readSome(Conn& c) {
        char chunk[16384];
        const ssize_t got = ::recv(c.fd, chunk, sizeof chunk, MSG_DONTWAIT);
        if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return Read::Gone;
        if (got <= 0 || c.draining) return Read::Nothing;
        c.buf.append(chunk, size_t(got));
        return Read::Grew;
    }

    /// After bytes came (or a connection returned from a worker): hand a whole request on.
    /// False if the connection stays in the loop.
    bool advance(Conn& c) {
        if (c.draining) return false;
        if (!c.buf.empty() && !c.started) {
            c.started = true;
            c.deadline = Clock::now() + std::chrono::milliseconds(lim.requestMs);
        }
        if (c.buf.empty()) return false;
        Verdict v = judge(c.buf, lim);
        if (v.status) {
            refuse(c, v);
            return false;
        }
        if (v.expectsContinue && !c.continued) {
            // The body waits for this (curl sends it after a second otherwise).
            static const char cont[] = "HTTP/1.1 100 Continue\r\n\r\n";
            (void)::send(c.fd, cont, sizeof cont - 1, MSG_DONTWAIT | MSG_NOSIGNAL);
            c.continued = true;
        }
        c.requestBytes = v.bytes;
        return v.bytes > 0;
    }

    void pollLoop() {
        std::vector<std::unique_ptr<Conn>> conns;
        std::vector<pollfd> fds;
        char chunk[16384];
        for (;;) {
            std::vector<std::unique_ptr<Conn>> arrived;
            {
                std::lock_guard lock(mutex);
                if (stopping) break;
                arrived.swap(incoming);
            }
            // A connection back from a worker may already hold its next request.
            for (auto& c : arrived) {
                if (advance(*c)) {
                    dispatch(std::move(c));
                } else {
                    conns.push_back(std::move(c));
                }
            }
            auto now = Clock::now();
            int timeout = 1000;
            fds.assign(1, pollfd{wake[0], POLLIN, 0});
            for (auto& c : conns) {
                fds.push_back({c->fd, POLLIN, 0});
                auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(c->deadline - now).count();
                timeout = int(std::max<long long>(0, std::min<long long>(timeout, ms + 1)));
            }
            int n = ::poll(fds.data(), nfds_t(fds.size()), timeout);
            if (n < 0 && errno != EINTR) break;
            if (fds[0].revents & POLLIN)
                while (::read(wake[0], chunk, sizeof chunk) > 0) {
                }
            now = Clock::now();
            std::vector<std::unique_ptr<Conn>> keep;
            for (size_t i = 0; i < conns.size(); ++i) {
                std::unique_ptr<Conn>& c = conns[i];
                const short ev = fds[i + 1].revents;
                const Read r = (ev & (POLLIN | POLLHUP | POLLERR)) ? readSome(*c) : Read::Nothing;
                const bool gone = r == Read::Gone, grew = r == Read::Grew;
                if (gone) {
                    close(std::move(c));
                    continue;
                }
                if (grew && advance(*c)) {
                    dispatch(std::move(c));
                    continue;
                }
                if (now >= c->deadline) {
                    if (c->started && !c->draining)
                        sendRefusal(c->fd, 408, "Request Timeout",
                                    "refused: the request did not arrive within " +
                                        std::to_string(lim.requestMs / 1000) + " s");
                    close(std::move(c));
                    continue;
                }
                keep.push_back(std::move(c));
            }
            conns = std::move(keep);
        }
        for (auto& c : conns) close(std::move(c));
    }

    static void signal(int fd) {
        uint64_t one = 1;
        (void)!::write(fd, &one, sizeof one);
    }

    void dispatch(std::unique_ptr<Conn> c) {
        std::lock_guard lock(mutex);
        if (idle.empty()) {
            ready.push_back(std::move(c));
            // A worker lingering on a quiet connection gives it back and takes this one.
            if (!lingering.empty()) {
                signal(lingering.back()->preempt);
                lingering.pop_back();
            }
            return;
        }
        Worker* w = idle.back();
        idle.pop_back();
        w->job = std::move(c);
        w->wake.notify_one();
    }

    /// After answering on `c` (kept alive): waits on it for its next request, which the page
    /// often sends at once, and returns it when whole; otherwise gives it back to the loop (after
    /// lingerMs, when another request waits for a worker, or when a refusal drains it) or closes
    /// it, and returns null. Bytes are judged as the loop judges them (advance).
    std::unique_ptr<Conn> linger(Worker& self, std::unique_ptr<Conn> c) {
        if (advance(*c)) return c;  // already here (pipelined)
        uint64_t drained;
        while (::read(self.preempt, &drained, sizeof drained) > 0) {
        }
        {
            std::lock_guard lock(mutex);
            if (c->draining || stopping || !ready.empty() || lim.lingerMs <= 0)
                incoming.push_back(std::move(c));
            else
                lingering.push_back(&self);
        }
        if (!c) {
            poke();
            return nullptr;
        }
        const auto until = std::min(c->deadline, Clock::now() + std::chrono::milliseconds(lim.lingerMs));
        bool whole = false, gone = false;
        for (;;) {
            auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
            if (ms < 0) break;
            pollfd p[2] = {{c->fd, POLLIN, 0}, {self.preempt, POLLIN, 0}};
            int n = ::poll(p, 2, int(ms) + 1);
            if (n < 0 && errno != EINTR) break;
            if (n <= 0) continue;
            if (p[1].revents) break;  // preempted, or stopping
            if (p[0].revents & (POLLIN | POLLHUP | POLLERR)) {
                const Read r = readSome(*c);  // c is not draining here: a refusal ends the wait below
                if (r == Read::Gone) {
                    gone = true;
                    break;
                }
                if (r == Read::Grew) {
                    if (advance(*c)) {
                        whole = true;
                        break;
                    }
                    if (c->draining) break;
                }
            }
        }
        bool stop;
        {
            std::lock_guard lock(mutex);
            lingering.erase(std::remove(lingering.begin(), lingering.end(), &self), lingering.end());
            stop = stopping;
            if (!whole && !gone && !stop) incoming.push_back(std::move(c));
        }
        if (gone || stop) {
            close(std::move(c));
            return nullptr;
        }
        if (whole) return c;
        poke();
        return nullptr;
    }

    void work(Worker& self) {
        std::unique_ptr<Conn> c;  // a request in hand, from linger()
        for (;;) {
            if (!c) {
                std::unique_lock lock(mutex);
                if (!stopping && ready.empty()) {
                    idle.push_back(&self);
                    self.wake.wait(lock, [&] { return stopping || self.job; });
                }
                if (stopping) return;
                if (self.job) {
                    c = std::move(self.job);
                } else {
                    c = std::move(ready.front());
                    ready.pop_front();
                }
            }
            bool closed = false;
            bool ok;
            {
                RequestStream strm(c->fd, c->buf, c->requestBytes,
                                   int(server.write_timeout_sec_ * 1000 + server.write_timeout_usec_ / 1000));
                ok = server.process_request(strm, false, closed, nullptr);
            }
            c->buf.erase(0, c->requestBytes);
            c->requestBytes = 0;
            c->started = false;
            c->continued = false;
            c->deadline = Clock::now() + std::chrono::milliseconds(lim.idleMs);
            bool stop;
            {
                std::lock_guard lock(mutex);
                stop = stopping;
            }
            if (!ok || closed || stop) {
                close(std::move(c));
                continue;
            }
            c = linger(self, std::move(c));
        }
    }

    void admit(int fd) {
        // No Nagle delay between a response's headers and its image (40 ms with delayed ACKs).
        int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        auto c = std::make_unique<Conn>();
        c->fd = fd;
        c->peer = peerOf(fd);
        c->deadline = Clock::now() + std::chrono::milliseconds(lim.idleMs);
        {
            std::lock_guard lock(mutex);
            int& mine = perPeer[c->peer];
            if (!stopping && mine < lim.perPeer && open < lim.total) {
                ++mine;
                ++open;
                incoming.push_back(std::move(c));
            } else {
                if (mine == 0) perPeer.erase(c->peer);
            }
        }
        if (c) {
            sendRefusal(fd, 503, "Service Unavailable", "refused: too many connections from this address");
            ::shutdown(fd, SHUT_RDWR);
            ::close(fd);
            return;
        }
        poke();
    }

    void stop() {
        {
            std::lock_guard lock(mutex);
            if (stopping && !loop.joinable()) return;
            stopping = true;
        }
        {
            std::lock_guard lock(mutex);
            for (auto& w : workers) {
                w->wake.notify_one();
                signal(w->preempt);
            }
        }
        poke();
        if (loop.joinable()) loop.join();
        for (auto& w : workers)
            if (w->thread.joinable()) w->thread.join();
        std::vector<std::unique_ptr<Conn>> rest;
        {
            std::lock_guard lock(mutex);
            for (auto& c : incoming) rest.push_back(std::move(c));
            for (auto& c : ready) rest.push_back(std::move(c));
            for (auto& w : workers)
                if (w->job) rest.push_back(std::move(w->job));
            incoming.clear();
            ready.clear();
            idle.clear();
        }
        for (auto& w : workers) ::close(w->preempt);
        workers.clear();
        for (auto& c : rest) close(std::move(c));
        ::close(wake[0]);
        ::close(wake[1]);
        wake[0] = wake[1] = -1;
    }
};

GuardedServer::GuardedServer(ConnectionLimits limits) : m(std::make_unique<Impl>(*this, limits)) {
    new_task_queue = [] { return new InlineQueue; };
    set_payload_max_length(limits.maxBodyBytes);
}

GuardedServer::~GuardedServer() {
    shutdownConnections();
}

void GuardedServer::widenBacklog() {
    ::listen(svr_sock_, SOMAXCONN);  // on a listening socket, Linux takes the new backlog
}

void GuardedServer::shutdownConnections() {
    m->stop();
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
    m->admit(sock);
    return true;
}

}  // namespace j4d::studio
