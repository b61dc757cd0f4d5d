// Who may do what on troupe-view's HTTP port (tools/viewer/http_guard.hpp):
// a Host that is not the viewer, a WebSocket from a page of another origin,
// and a control without the run's token are refused.
#include "http_guard.hpp"

#include <gtest/gtest.h>

#include <set>

namespace {

using troupe::view::check_request;
using troupe::view::GuardConfig;
using troupe::view::HttpRequest;

const GuardConfig kLocal{"127.0.0.1", 8080, "0123456789abcdef0123456789abcdef"};

HttpRequest get(std::string path, std::string host, std::string query = "", std::string origin = "") {
    HttpRequest r{"GET", std::move(path), std::move(query), {{"Host", std::move(host)}}};
    if (!origin.empty()) r.headers.emplace_back("Origin", std::move(origin));
    return r;
}

}  // namespace

TEST(ViewerGuard, ThePageIsServedToEachNameOfTheViewerAndToNoOther) {
    // A loopback name with any port: a port forwarded to the viewer's (ssh -L 9000:127.0.0.1:8080) is named by its own.
    for (const char* host : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST:8080", "[::1]:8080", "localhost:9000", "127.0.0.1"})
        EXPECT_EQ(check_request(get("/", host), kLocal).status, 200) << host;
    // DNS rebinding: a name of the attacker's that resolves to 127.0.0.1.
    for (const char* host : {"evil.example.com:8080", "evil.example.com:9000", "127.0.0.1:80a", "127.0.0.1:", "",
                             "127.0.0.1:8080.evil.example.com"})
        EXPECT_EQ(check_request(get("/frame.json", host), kLocal).status, 421) << host;
    HttpRequest none{"GET", "/", "", {}};
    EXPECT_EQ(check_request(none, kLocal).status, 400);
    HttpRequest two = get("/", "127.0.0.1:8080");
    two.headers.emplace_back("host", "evil.example.com:8080");
    EXPECT_EQ(check_request(two, kLocal).status, 400);
    HttpRequest post = get("/", "127.0.0.1:8080");
    post.method = "POST";
    EXPECT_EQ(check_request(post, kLocal).status, 405);
}

TEST(ViewerGuard, OnEveryInterfaceAnAddressIsANameOfTheViewerButAHostNameIsNot) {
    const GuardConfig all{"0.0.0.0", 8080, "t"};
    EXPECT_EQ(check_request(get("/", "192.168.1.20:8080"), all).status, 200);
    EXPECT_EQ(check_request(get("/", "[fe80::1]:8080"), all).status, 200);
    EXPECT_EQ(check_request(get("/", "evil.example.com:8080"), all).status, 421);
    EXPECT_EQ(check_request(get("/", "1.2.3:8080"), all).status, 421);
    const GuardConfig one{"10.0.0.5", 80, "t"};
    EXPECT_EQ(check_request(get("/", "10.0.0.5"), one).status, 200);  // a browser leaves out :80
    EXPECT_EQ(check_request(get("/", "10.0.0.6"), one).status, 421);
}

TEST(ViewerGuard, AWebSocketFromAnotherOriginIsRefusedAndOnlyTheTokenGivesControl) {
    const auto ws = [](std::string query, std::string origin) {
        return check_request(get("/ws", "127.0.0.1:8080", std::move(query), std::move(origin)), kLocal);
    };
    const auto evil = ws("token=" + kLocal.token, "http://evil.example.com");
    EXPECT_EQ(evil.status, 403);
    EXPECT_FALSE(evil.may_control);
    EXPECT_EQ(ws("token=" + kLocal.token, "null").status, 403);
    EXPECT_EQ(ws("token=" + kLocal.token, "http://127.0.0.1:8081").status, 403);
    EXPECT_EQ(ws("token=" + kLocal.token, "https://127.0.0.1:8080").status, 403);

    const auto own = ws("token=" + kLocal.token, "http://127.0.0.1:8080");
    EXPECT_EQ(own.status, 200);
    EXPECT_TRUE(own.may_control);
    EXPECT_FALSE(ws("a=1&token=" + kLocal.token, "http://localhost:8080").may_control) << "an origin other than the Host reached";
    const auto by = [](std::string host, std::string origin) {
        return check_request(get("/ws", host, "a=1&token=" + kLocal.token, std::move(origin)), kLocal);
    };
    EXPECT_TRUE(by("localhost:8080", "http://localhost:8080").may_control);
    // Through a forwarded port the page's origin is the forwarded one, as is Host.
    EXPECT_TRUE(by("localhost:9000", "http://localhost:9000").may_control);
    EXPECT_EQ(by("localhost:9000", "http://localhost:8080").status, 403);
    // Without the token (or with a wrong one, or one a byte short) a page only watches.
    for (const std::string& q : {std::string(""), std::string("token="), "token=" + kLocal.token.substr(1),
                                "token=" + kLocal.token + "0", std::string("token=0123456789abcdef0123456789abcdee")}) {
        const auto v = ws(q, "http://127.0.0.1:8080");
        EXPECT_EQ(v.status, 200) << q;
        EXPECT_FALSE(v.may_control) << q;
    }
    // An upgrade on another path is checked as the WebSocket is.
    HttpRequest other = get("/index.html", "127.0.0.1:8080", "", "http://evil.example.com");
    other.headers.emplace_back("Upgrade", "websocket");
    EXPECT_EQ(check_request(other, kLocal).status, 403);
    // A plain page from anywhere is not refused for its Origin (a browser keeps a foreign page from reading it).
    EXPECT_EQ(check_request(get("/frame.json", "127.0.0.1:8080", "", "http://evil.example.com"), kLocal).status, 200);
    // No token configured: nobody controls.
    EXPECT_FALSE(check_request(get("/ws", "127.0.0.1:8080", "token="), GuardConfig{"127.0.0.1", 8080, ""}).may_control);
}

TEST(ViewerGuard, TokensAreRandomHexAndComparedWhole) {
    std::set<std::string> seen;
    for (int i = 0; i < 100; ++i) {
        const std::string t = troupe::view::make_token();
        EXPECT_EQ(t.size(), 32u);
        EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos);
        seen.insert(t);
    }
    EXPECT_EQ(seen.size(), 100u);
    EXPECT_TRUE(troupe::view::same_secret("abc", "abc"));
    EXPECT_FALSE(troupe::view::same_secret("abc", "abd"));
    EXPECT_FALSE(troupe::view::same_secret("abc", "ab"));
    EXPECT_EQ(troupe::view::query_value("a=1&token=x&b", "token"), "x");
    EXPECT_EQ(troupe::view::query_value("xtoken=1", "token"), "");
}
