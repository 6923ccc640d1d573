#include "studio/request_guard.h"

#include <algorithm>
#include <cctype>

namespace j4d::studio {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

/// The host part of a Host header ("[::1]:8080" -> "::1", "Localhost:80" -> "localhost"), or ""
/// when it is malformed (a port that is not digits, an unclosed bracket).
std::string hostPart(const std::string& header) {
    std::string h = lower(header), port;
    if (!h.empty() && h[0] == '[') {
        size_t close = h.find(']');
        if (close == std::string::npos) return "";
        std::string rest = h.substr(close + 1);
        if (!rest.empty() && rest[0] != ':') return "";
        port = rest.empty() ? "" : rest.substr(1);
        h = h.substr(1, close - 1);
    } else {
        size_t colon = h.find(':');
        if (colon != std::string::npos) {
            port = h.substr(colon + 1);
            h = h.substr(0, colon);
        }
    }
    if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5) return "";
    if (!h.empty() && h.back() == '.') h.pop_back();  // "localhost." is localhost
    return h;
}

}  // namespace

bool hostAllowed(const std::string& hostHeader, const std::string& boundHost, const std::string& localAddr) {
    std::string h = hostPart(hostHeader);
    if (h.empty()) return false;
    if (h == "localhost" || h == "127.0.0.1" || h == "::1") return true;
    if (h == lower(boundHost) && boundHost != "0.0.0.0" && boundHost != "::") return true;
    // An address literal is never rebound: the one this connection came in on is this server.
    std::string local = lower(localAddr);
    if (local.rfind("::ffff:", 0) == 0) local = local.substr(7);
    return !local.empty() && h == local;
}

std::string crossSiteRefusal(const std::string& method, const std::string& path, const std::string& hostHeader,
                             const std::string& origin, const std::string& secFetchSite) {
    const bool reads = method == "GET" || method == "HEAD";
    const std::string site = lower(secFetchSite);
    if (reads) {
        // The page itself may be opened from anywhere (a link, the address bar); its API and
        // files only by the page.
        if (path != "/" && !site.empty() && site != "same-origin" && site != "none")
            return "a " + site + " read of the studio's API or files";
        return "";
    }
    if (!site.empty() && site != "same-origin") return "a " + site + " " + method + " request";
    if (!origin.empty() && lower(origin) != "http://" + lower(hostHeader))
        return "a " + method + " request from the page of another origin (" + origin + ")";
    return "";
}

std::string tokenCookieName(int port) {
    return "julia4d_studio_" + std::to_string(port);
}

std::string tokenCookie(int port, const std::string& token) {
    return tokenCookieName(port) + "=" + token + "; Path=/; HttpOnly; SameSite=Strict";
}

std::string cookieValue(const std::string& header, const std::string& name) {
    size_t at = 0;
    while (at < header.size()) {
        size_t end = header.find(';', at);
        if (end == std::string::npos) end = header.size();
        std::string part = header.substr(at, end - at);
        at = end + 1;
        size_t b = part.find_first_not_of(' ');
        if (b == std::string::npos) continue;
        part = part.substr(b);
        size_t eq = part.find('=');
        if (eq != std::string::npos && part.substr(0, eq) == name) {
            std::string v = part.substr(eq + 1);
            while (!v.empty() && v.back() == ' ') v.pop_back();
            return v;
        }
    }
    return "";
}

}  // namespace j4d::studio
