#pragma once
// The studio's connections, read by one poll loop in front of cpp-httplib's request handling.
// cpp-httplib 0.11 (Debian 12) gives each connection a worker that reads it with a per-read
// timeout and no bound on the number of header lines: eight clients trickling a header line
// every few seconds held every worker, and 32 MB of headers were buffered whole. Here a request
// (head and body) is read by the loop under a deadline and byte bounds, and only a whole request
// reaches a worker, so a slow or huge client costs one socket, never a worker. Each limit is
// answered at once with its status: 431, 413, 408, 411, 503. The worker that answered a request
// waits on that connection for its next one a while (a page's draft is followed at once by its
// full frame), which spares the hand-off through the loop; it gives the connection back as soon
// as another request waits for a worker.

#include <httplib.h>
#include <memory>

namespace j4d::studio {

struct ConnectionLimits {
    size_t maxHeadBytes = 64 * 1024;  // request line and headers together (431)
    size_t maxBodyBytes = 64 * 1024;  // Content-Length, judged before a byte of the body (413)
    int perPeer = 32;                 // connections open from one address (503)
    int total = 256;                  // connections open at all (503)
    int workers = 8;                  // threads answering whole requests
    int requestMs = 10000;            // from a request's first byte to its last (408)
    int idleMs = 5000;                // a kept-alive connection waiting for its next request
    int lingerMs = 2000;              // the worker that answered waits this long for the next one
};

class GuardedServer : public httplib::Server {
  public:
    explicit GuardedServer(ConnectionLimits limits = {});
    ~GuardedServer() override;
    /// Call after binding: cpp-httplib listens with a backlog of 5, so a page's burst of
    /// connections (or a few idle ones) waited a second for the SYN to be sent again.
    void widenBacklog();
    /// Closes every connection and stops the loop and the workers; call after listen returned.
    void shutdownConnections();

  private:
    // cpp-httplib's listening loop hands each accepted socket here (on its own thread, through
    // an inline task queue): it joins the poll loop.
    bool process_and_close_socket(socket_t sock) override;

    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace j4d::studio
