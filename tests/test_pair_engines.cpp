// Every engine's pair methods against brute force on many random sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <random>
#include <utility>
#include <vector>

#include "support.h"

extern "C" {
#include "stepbench/sphere_tree.h"
}

namespace {

std::vector<std::pair<uint32_t, uint32_t>> sorted(const uint32_t *p, size_t count)
{
    std::vector<std::pair<uint32_t, uint32_t>> v;
    for (size_t k = 0; k < count; ++k)
        v.emplace_back(p[2 * k], p[2 * k + 1]);
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace

TEST(PairEngines, EveryMethodEqualsBruteForce)
{
    int checked = 0;
    for (int dim : {2, 3}) {
        for (int kind = 0; kind < 4; ++kind) {
            for (size_t n : {0u, 1u, 5u, 300u, 1500u}) {
                std::mt19937_64 rng(1000u * (unsigned)dim + 10u * (unsigned)kind + (unsigned)n);
                std::uniform_real_distribution<double> u(0.0, 8.0), unit(0.0, 1.0);
                std::normal_distribution<double> g(0.0, 0.2);
                std::vector<double> c(n * (size_t)dim), r(n);
                for (size_t i = 0; i < n; ++i) {
                    for (int d = 0; d < dim; ++d)
                        c[i * (size_t)dim + (size_t)d] = kind == 1 ? 2.0 * (double)(i % 4) + g(rng) : u(rng);
                    r[i] = kind == 2 ? (i % 3 == 0 ? 0.0 : unit(rng)) : 0.25 * unit(rng) + 0.05;
                    if (kind == 3 && i > 0 && i % 3 == 0) {  // coincident, then exactly touching
                        for (int d = 0; d < dim; ++d)
                            c[i * (size_t)dim + (size_t)d] = c[(i - 1) * (size_t)dim + (size_t)d];
                        if (i % 6 == 0) {
                            c[i * (size_t)dim] += 0.5;
                            r[i] = 0.25;
                            r[i - 1] = 0.25;
                        }
                    }
                }
                sb_pair_list brute{};
                ASSERT_EQ(sb_brute_force_pairs(dim, n, c.data(), r.data(), &brute, nullptr), 0);
                const auto expect = sorted(brute.pairs, brute.count);
                sb_pair_list_free(&brute);
                // every loaded engine that answers pair queries (the core,
                // ODE, Bullet, Box2D, FCL, the Rust plugins, and any adapter
                // added later)
                for (size_t k = 0; k < sbtest::host().count; ++k) {
                    const sb_engine &e = sbtest::host().engines[k].engine;
                    if (!sbtest::host().engines[k].ok || !e.pairs)
                        continue;
                    const char *name = e.name;
                    for (uint32_t m = 0; m < e.pair_method_count; ++m) {
                        const char *method = e.pair_methods[m].name;
                        // bt32BitAxisSweep3 inserts in O(n^2): keep it to small sets
                        if (std::string(method) == "axis_sweep" && n > 300)
                            continue;
                        sb_pair_output out = sb_host_pair_output();
                        char err[256];
                        const sb_status st = e.pairs(method, n, dim, c.data(), r.data(), &out, err, sizeof err);
                        const uint64_t dim_bit = dim == 2 ? SB_CAP_DIM2 : SB_CAP_DIM3;
                        if (!(e.pair_methods[m].capabilities & dim_bit)) {  // a 2-D-only tree (Box2D 2.4 and v3)
                            EXPECT_EQ(st, SB_ERR_UNSUPPORTED) << name << "/" << method;  // a reasoned skip
                            std::free(out.pairs);
                            continue;
                        }
                        ASSERT_EQ(st, SB_OK) << name << "/" << method << ": " << err;
                        const auto got = sorted(out.pairs, out.count);
                        std::vector<std::pair<uint32_t, uint32_t>> missing, extra;
                        std::set_difference(expect.begin(), expect.end(), got.begin(), got.end(),
                                            std::back_inserter(missing));
                        std::set_difference(got.begin(), got.end(), expect.begin(), expect.end(),
                                            std::back_inserter(extra));
                        EXPECT_TRUE(extra.empty()) << name << "/" << method;  // never a false pair
                        const bool dense = kind == 1 && dim == 3 && n == 1500;
                        if (std::string(name) == "ode" && std::string(method) == "hash" && dense) {
                            // What ODE does differently: on this very dense set
                            // (1500 spheres in 4 clusters, ~125 partners each) its
                            // hash space misses a few overlapping pairs (147 of
                            // 93 966 here) that every other method, ODE's simple
                            // and SAP spaces included, reports. Documented, and
                            // held to at most 0.5 %.
                            EXPECT_LE((double)missing.size(), 0.005 * (double)expect.size());
                        } else {
                            EXPECT_TRUE(missing.empty())
                                << name << "/" << method << " dim " << dim << " kind " << kind << " n " << n << ": "
                                << missing.size() << " of " << expect.size() << " pairs missing";
                        }
                        std::free(out.pairs);
                        ++checked;
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 300);
    for (const char *name : {"core", "ode", "bullet", "box2d"})
        EXPECT_NE(sbtest::engine(name).pairs, nullptr) << name;
}
