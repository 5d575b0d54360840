// Scene loading: defaults and what the shipped scenes contain. The error
// messages for bad input are checked through the CLI (test_cli.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support.h"

TEST(SceneLoad, Defaults)
{
    sbtest::Parsed p(R"({"duration": 2, "particles": [{"x": [1, 2, 3]}, {"x": [1, 2, 7]}],
                 "springs": [{"a": 0, "b": 1, "k": 5}]})", "t.json");
    ASSERT_EQ(p.error, "");
    EXPECT_STREQ(p.s.name, "t");  // from the file name
    EXPECT_EQ(p.s.dim, 3);
    EXPECT_EQ(p.s.gravity[1], -9.81);
    EXPECT_EQ(p.s.samples, 100);
    EXPECT_EQ(p.s.particles[0].mass, 1.0);
    EXPECT_EQ(p.s.particles[0].radius, 0.0);
    EXPECT_EQ(p.s.springs[0].rest, 4.0);  // the initial distance
    EXPECT_EQ(p.s.springs[0].damping, 0.0);
    EXPECT_EQ(p.s.reference, SB_REFERENCE_AUTO);
}

TEST(SceneLoad, TwoDimensionalScenesTakeTwoOrThreeComponents)
{
    sbtest::Parsed p(R"({"dim": 2, "duration": 1, "gravity": [0, -1],
                 "particles": [{"x": [1, 2]}, {"x": [3, 4, 0], "v": [1, 1]}]})");
    ASSERT_EQ(p.error, "");
    EXPECT_EQ(p.s.gravity[1], -1.0);
    EXPECT_EQ(p.s.gravity[2], 0.0);
    EXPECT_EQ(p.s.particles[1].x[0], 3.0);
}

TEST(SceneLoad, ShippedScenesLoadAndHaveTheirReferences)
{
    struct Expect { const char *name; sb_reference_form form; };
    for (const Expect &e : {Expect{"free_fall", SB_FORM_BALLISTIC}, Expect{"projectile", SB_FORM_BALLISTIC},
                            Expect{"drag_decay", SB_FORM_BALLISTIC},
                            Expect{"spring_oscillator", SB_FORM_OSCILLATOR_LINE},
                            Expect{"damped_oscillator", SB_FORM_OSCILLATOR_LINE},
                            Expect{"stiff_chain", SB_FORM_NONE}, Expect{"cloth", SB_FORM_NONE}}) {
        sbtest::Scene scene(e.name);
        sb_reference ref;
        EXPECT_EQ(sb_reference_detect(&scene.s, &ref, nullptr, 0), e.form) << e.name;
        EXPECT_STREQ(scene.s.name, e.name);
    }
    sbtest::Scene chain("stiff_chain");
    double soft = 0, stiff = 0;
    for (size_t k = 0; k < chain.s.spring_count; ++k) {
        if (chain.s.springs[k].k > 1e7)
            stiff = chain.s.springs[k].k;
        else
            soft = chain.s.springs[k].k;
    }
    EXPECT_EQ(stiff / soft, 1e4);  // one spring 10^4 times stiffer
}

TEST(SceneLoad, ReferenceNoneTurnsTheClosedFormOff)
{
    sbtest::Parsed p(R"({"duration": 1, "particles": [{"x": [0, 0, 0]}], "reference": {"kind": "none"}})");
    ASSERT_EQ(p.error, "");
    sb_reference ref;
    EXPECT_EQ(sb_reference_detect(&p.s, &ref, nullptr, 0), SB_FORM_NONE);
}
