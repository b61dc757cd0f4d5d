// What a page may send troupe-view (tools/viewer/page_messages.hpp): every
// field checked, a bad message answered with an error (never thrown out of
// the web server), a control taken only from a page with the token.
#include "page_messages.hpp"
#include "web_server.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using troupe::view::apply_page_message;
using troupe::view::PageReply;
using troupe::view::PageView;

// As LiveSource and ReplaySource take a command (their own parse), without a trial or a log.
struct LiveLike final : troupe::view::Controls {
    std::vector<troupe::view::LiveCommand> taken;
    std::string command(const nlohmann::json& msg) override {
        taken.push_back(troupe::view::parse_live_command(msg));
        return "";
    }
};
struct ReplayLike final : troupe::view::Controls {
    std::vector<troupe::view::ReplayCommand> taken;
    std::string command(const nlohmann::json& msg) override {
        taken.push_back(troupe::view::parse_replay_command(msg));
        return "";
    }
};

}  // namespace

// Each of these once ended troupe-view with an uncaught nlohmann::json type error.
TEST(ViewerPageMessages, FieldsOfTheWrongTypeAreAnsweredWithAnErrorNotACrash) {
    LiveLike live;
    ReplayLike replay;
    PageView view;
    for (const char* text : {R"({"cmd":"lasers","on":1})", R"({"cmd":"select","robot":"x"})", R"({"cmd":"step","steps":"x"})"}) {
        const PageReply r = apply_page_message(text, view, true, live);
        EXPECT_FALSE(r.ok) << text;
        EXPECT_FALSE(r.error.empty()) << text;
    }
    for (const char* text : {R"({"cmd":"seek","step":"x"})", R"({"cmd":"speed","x":"fast"})", R"({"cmd":"seek"})",
                             R"({"cmd":"speed","x":0})", R"({"cmd":"speed","x":1e300})", R"({"cmd":"seek","step":1.5})",
                             R"({"cmd":"seek","step":18446744073709551615})"}) {
        const PageReply r = apply_page_message(text, view, true, replay);
        EXPECT_FALSE(r.ok) << text;
    }
    EXPECT_TRUE(live.taken.empty());
    EXPECT_TRUE(replay.taken.empty());
    EXPECT_EQ(view.options.selected, -1);
    EXPECT_FALSE(view.options.lasers);
    const PageReply r = apply_page_message(R"({"cmd":"step","steps":"x"})", view, true, live);
    EXPECT_NE(r.error.find("'steps'"), std::string::npos) << r.error;
    EXPECT_EQ(troupe::view::error_json(r)["type"], "error");
}

TEST(ViewerPageMessages, ShapesThatAreNotAMessageAreAnswered) {
    LiveLike live;
    PageView view;
    for (const std::string& text : {std::string("not json"), std::string("[1,2]"), std::string("{}"), std::string(R"({"cmd":7})"),
                                   std::string(R"({"cmd":"fly"})"), std::string(R"({"cmd":"step","steps":0})"),
                                   std::string(R"({"cmd":"step","steps":2147483648})"), std::string(R"({"cmd":"select","robot":-2})"),
                                   std::string(5000, ' ')}) {
        EXPECT_FALSE(apply_page_message(text, view, true, live).ok) << text;
    }
    EXPECT_TRUE(live.taken.empty());
}

TEST(ViewerPageMessages, GoodMessagesActAndControlsNeedTheToken) {
    LiveLike live;
    PageView view;
    EXPECT_TRUE(apply_page_message(R"({"cmd":"select","robot":2})", view, false, live).ok);
    EXPECT_TRUE(apply_page_message(R"({"cmd":"lasers","on":true})", view, false, live).ok);
    EXPECT_EQ(view.options.selected, 2);
    EXPECT_TRUE(view.options.lasers);
    const PageReply refused = apply_page_message(R"({"cmd":"pause"})", view, false, live);
    EXPECT_FALSE(refused.ok);
    EXPECT_TRUE(refused.control_refused);
    EXPECT_TRUE(live.taken.empty());
    EXPECT_TRUE(apply_page_message(R"({"cmd":"step","steps":5})", view, true, live).ok);
    EXPECT_TRUE(apply_page_message(R"({"cmd":"end"})", view, true, live).ok);
    ASSERT_EQ(live.taken.size(), 2u);
    EXPECT_EQ(live.taken[0].kind, troupe::view::LiveCommand::Kind::Step);
    EXPECT_EQ(live.taken[0].steps, 5);
    EXPECT_EQ(live.taken[1].kind, troupe::view::LiveCommand::Kind::End);

    ReplayLike replay;
    EXPECT_TRUE(apply_page_message(R"({"cmd":"seek","step":432})", view, true, replay).ok);
    EXPECT_TRUE(apply_page_message(R"({"cmd":"speed","x":100})", view, true, replay).ok);
    ASSERT_EQ(replay.taken.size(), 2u);
    EXPECT_EQ(replay.taken[0].step, 432);
    EXPECT_EQ(replay.taken[1].speed, 100.0);
    EXPECT_FALSE(apply_page_message(R"({"cmd":"end"})", view, true, replay).ok);  // not a replay's command
}
