// The order fit on synthetic data, where the right answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

extern "C" {
#include "fit.h"
}

TEST(Fit, PowerLawGivesItsExponent)
{
    for (double p : {1.0, 2.0, 4.0}) {
        std::vector<double> h, e, floor;
        for (int k = 0; k < 8; ++k) {
            h.push_back(0.1 / std::pow(2.0, k));
            e.push_back(3.0 * std::pow(h.back(), p));
            floor.push_back(1e-300);
        }
        const sb_order_fit f = sb_fit_order(h.data(), e.data(), floor.data(), h.size(), 1e9, 4);
        ASSERT_TRUE(f.ok);
        EXPECT_NEAR(f.order, p, 1e-12);  // exact data: round-off only
        EXPECT_EQ(f.count, 8u);
    }
}

TEST(Fit, SkipsThePreAsymptoticHeadAndTheRoundOffTail)
{
    std::vector<double> h, e, floor;
    for (int k = 0; k < 12; ++k) {
        h.push_back(0.1 / std::pow(2.0, k));
        double err = std::pow(h.back(), 2.0);
        if (k < 3)
            err = 0.5;  // saturated: not yet asymptotic
        if (k >= 9)
            err = 1e-9;  // the floor
        e.push_back(err);
        floor.push_back(2e-9);
    }
    const sb_order_fit f = sb_fit_order(h.data(), e.data(), floor.data(), h.size(), 1.0, 4);
    ASSERT_TRUE(f.ok);
    EXPECT_EQ(f.first, 3u);
    EXPECT_EQ(f.count, 6u);
    EXPECT_NEAR(f.order, 2.0, 1e-12);
}

TEST(Fit, AllAtTheFloorIsExact)
{
    const double h[4] = {0.1, 0.05, 0.025, 0.0125}, e[4] = {1e-15, 2e-15, 1e-15, 3e-15},
                 floor[4] = {1e-12, 1e-12, 1e-12, 1e-12};
    const sb_order_fit f = sb_fit_order(h, e, floor, 4, 1.0, 4);
    EXPECT_FALSE(f.ok);
    EXPECT_TRUE(f.exact);
}

TEST(Fit, TooFewStraightPointsIsNoFit)
{
    const double h[5] = {0.1, 0.05, 0.025, 0.0125, 0.00625};
    const double e[5] = {1e-2, 2.5e-3, 1e-3, 1e-4, 3e-6};  // local slopes 2, 1.3, 3.3, 5
    const double floor[5] = {0, 0, 0, 0, 0};
    const sb_order_fit f = sb_fit_order(h, e, floor, 5, 1.0, 4);
    EXPECT_FALSE(f.ok);
    EXPECT_FALSE(f.exact);
}
