// Box2D's profile timers read no clock in a program that links the core
// (server/core/box2d_timers.hpp): a step that takes a measurable time leaves
// every b2Profile field at 0. With libbox2d's own timers the step below reads
// tens of microseconds or more.
#include "box2d_timers.hpp"

#include <box2d/box2d.h>

#include <gtest/gtest.h>

#include <chrono>

namespace {

TEST(Box2DTimers, ReadNoClockInAStep) {
    troupe::quiet_box2d_timers();
    b2World world(b2Vec2(0.0f, 0.0f));
    b2CircleShape disc;
    disc.m_radius = 0.5f;
    b2FixtureDef fixture;
    fixture.shape = &disc;
    fixture.density = 1.0f;
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 40; ++j) {  // overlapping discs: 1,600 bodies pushed apart in islands of contacts
            b2BodyDef body;
            body.type = b2_dynamicBody;
            body.position.Set(0.6f * static_cast<float>(i), 0.6f * static_cast<float>(j));
            world.CreateBody(&body)->CreateFixture(&fixture);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 5; ++k) world.Step(0.01f, 8, 3);
    const double took_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_GT(took_ms, 0.05) << "the steps were too short to tell a quiet timer from a clock";
    const b2Profile& profile = world.GetProfile();
    EXPECT_EQ(profile.step, 0.0f);
    EXPECT_EQ(profile.collide, 0.0f);
    EXPECT_EQ(profile.solve, 0.0f);
    EXPECT_EQ(profile.solveInit, 0.0f);
    EXPECT_EQ(profile.solveVelocity, 0.0f);
    EXPECT_EQ(profile.solvePosition, 0.0f);
    EXPECT_EQ(profile.broadphase, 0.0f);
}

}  // namespace
