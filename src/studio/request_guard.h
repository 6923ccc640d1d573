#pragma once
// What a request must show besides the token, after Jupyter's and VS Code's local servers: a
// Host header naming this server (a DNS-rebinding page sends its own name), and, for anything
// that changes state, an Origin and Sec-Fetch-Site of this server's own page (a cross-site
// form or no-cors fetch sends the other site's). After the first load the token lives in an
// HttpOnly SameSite=Strict cookie, out of the address bar and out of the page's scripts.

#include <string>

namespace j4d::studio {

/// True if the Host header names this server: localhost, 127.0.0.1, [::1], the address it was
/// bound to, or the address literal the connection arrived at (`localAddr`), with any port.
bool hostAllowed(const std::string& hostHeader, const std::string& boundHost, const std::string& localAddr);

/// "" if a request may go on, else why it is refused (answered 403). State-changing methods
/// (anything but GET and HEAD) need Sec-Fetch-Site, when sent, to be same-origin and Origin,
/// when sent, to be http://<Host>; reads other than the page itself refuse a cross-site or
/// same-site (another port's page) Sec-Fetch-Site. Clients that send neither (curl, scripts)
/// are judged by the token alone.
std::string crossSiteRefusal(const std::string& method, const std::string& path, const std::string& hostHeader,
                             const std::string& origin, const std::string& secFetchSite);

/// The cookie that holds the token of the studio on `port` (cookies do not tell ports apart).
std::string tokenCookieName(int port);
/// The Set-Cookie value: HttpOnly, SameSite=Strict, the whole site.
std::string tokenCookie(int port, const std::string& token);
/// The value of cookie `name` in a Cookie header, or "".
std::string cookieValue(const std::string& cookieHeader, const std::string& name);

}  // namespace j4d::studio
