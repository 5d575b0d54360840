// The plugin ABI: the core's descriptor, and the host's version checks on
// descriptors that are older, newer, mismatched or truncated.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "support.h"

TEST(Abi, CoreDescriptorCarriesVersionAndSize)
{
    const sb_engine &e = sbtest::engine("core");
    EXPECT_EQ(e.abi_major, (uint32_t)SB_ABI_MAJOR);
    EXPECT_EQ(e.abi_minor, (uint32_t)SB_ABI_MINOR);
    EXPECT_EQ(e.struct_size, (uint32_t)sizeof(sb_engine));
    EXPECT_STREQ(e.name, "core");
    EXPECT_EQ(e.precision, SB_PRECISION_DOUBLE);
    EXPECT_EQ(e.method_count, 13u);
    for (const char *m : {"euler", "midpoint", "trapezoid", "rk4", "symplectic_euler", "symplectic_euler_x_first", "verlet",
                          "implicit_euler", "implicit_euler_1step", "implicit_midpoint", "bdf2", "implicit_gyroscopic",
                          "sequential_impulses"})
        EXPECT_NE(sb_engine_find_method(&e, m), nullptr) << m;
    // the implicit gyroscopic step has no particle version: it claims rigid bodies and the dimensions only
    EXPECT_EQ(sb_engine_find_method(&e, "implicit_gyroscopic")->capabilities,
              (uint64_t)(SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_RIGID_BODIES));
    // spheres in contact: 3-D rigid spheres on planes and each other
    EXPECT_EQ(sb_engine_find_method(&e, "sequential_impulses")->capabilities,
              (uint64_t)(SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS |
                         SB_CAP_RESTITUTION | SB_CAP_FRICTION));
}

namespace {
// A descriptor from a future minor version: the 1.0 fields, then more.
struct FutureEngine {
    sb_engine base;
    void *added_in_1_1;
    double added_in_1_2;
};

sb_engine fake(const sb_engine &real)
{
    sb_engine e = real;
    return e;
}
}  // namespace

TEST(Abi, HostRefusesAnotherMajorNamingBothVersions)
{
    sb_engine e = fake(sbtest::engine("core"));
    e.abi_major = SB_ABI_MAJOR + 1;
    e.abi_minor = 3;
    sb_engine out;
    char err[512];
    ASSERT_NE(sb_host_accept(&e, "libx.so", &out, err, sizeof err), 0);
    EXPECT_EQ(std::string(err), "plugin libx.so: built for ABI " + std::to_string(SB_ABI_MAJOR + 1) +
                                    ".3, this host speaks ABI " + std::to_string(SB_ABI_MAJOR) + "." +
                                    std::to_string(SB_ABI_MINOR) + "; not loaded");
}

TEST(Abi, HostRefusesATruncatedDescriptor)
{
    sb_engine e = fake(sbtest::engine("core"));
    e.struct_size = (uint32_t)offsetof(sb_engine, create);
    sb_engine out;
    char err[512];
    ASSERT_NE(sb_host_accept(&e, "libx.so", &out, err, sizeof err), 0);
    EXPECT_NE(std::string(err).find("plugin libx.so: truncated descriptor ("), std::string::npos) << err;
}

TEST(Abi, HostAcceptsANewerMinorAndReadsOnlyWhatItKnows)
{
    FutureEngine f;
    f.base = fake(sbtest::engine("core"));
    f.base.abi_minor = SB_ABI_MINOR + 2;
    f.base.struct_size = (uint32_t)sizeof(FutureEngine);
    f.added_in_1_1 = &f;
    f.added_in_1_2 = 42.0;
    sb_engine out;
    char err[512] = "";
    ASSERT_EQ(sb_host_accept(&f.base, "future.so", &out, err, sizeof err), 0) << err;
    EXPECT_STREQ(out.name, "core");
    EXPECT_EQ(out.create, f.base.create);
}

TEST(Abi, HostRefusesADescriptorWithoutRequiredFunctions)
{
    sb_engine e = fake(sbtest::engine("core"));
    e.step = nullptr;
    sb_engine out;
    char err[512];
    ASSERT_NE(sb_host_accept(&e, "libx.so", &out, err, sizeof err), 0);
    EXPECT_STREQ(err, "plugin libx.so: descriptor lacks a name, version or required function; not loaded");
}

TEST(Abi, CreateRejectsUnknownMethodsAndOptionsWithAMessage)
{
    const sb_engine &e = sbtest::engine("core");
    sbtest::Scene scene("free_fall");
    sb_instance *inst = reinterpret_cast<sb_instance *>(&scene);  // must be reset to NULL
    char err[256];
    EXPECT_EQ(e.create(&scene.s, "leapfrog", nullptr, 0, &inst, err, sizeof err), SB_ERR_INVALID);
    EXPECT_EQ(inst, nullptr);
    EXPECT_STREQ(err, "engine core has no method \"leapfrog\"");
    const sb_option opt{"tol", "1e-8"};
    EXPECT_EQ(e.create(&scene.s, "rk4", &opt, 1, &inst, err, sizeof err), SB_ERR_INVALID);
    EXPECT_STREQ(err, "method rk4 takes no option \"tol\"");
}
