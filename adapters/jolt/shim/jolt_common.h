// What the Jolt shim's two parts share: the object layers and the
// once-a-process runtime (allocator, factory, types).
#ifndef SB_JOLT_COMMON_H
#define SB_JOLT_COMMON_H

#include <Jolt/Jolt.h>

#include <Jolt/Core/Factory.h>
#include <Jolt/Physics/Collision/BroadPhase/BroadPhaseLayer.h>
#include <Jolt/Physics/Collision/ObjectLayer.h>
#include <Jolt/RegisterTypes.h>

#include <algorithm>
#include <utility>

namespace sbj {

using namespace JPH;

// Object layers: which bodies may touch. Statics touch moving particles;
// particles touch each other (and pinned particles) only with contact.pairs.
enum Layer : JPH::ObjectLayer { kStatic, kPinned, kMoving, kMovingPairs, kGhost, kLayerCount };

class BroadPhaseLayers final : public BroadPhaseLayerInterface {
public:
    uint GetNumBroadPhaseLayers() const override { return 2; }
    BroadPhaseLayer GetBroadPhaseLayer(ObjectLayer layer) const override
    {
        return BroadPhaseLayer(layer == kMoving || layer == kMovingPairs ? 1 : 0);
    }
#if defined(JPH_EXTERNAL_PROFILE) || defined(JPH_PROFILE_ENABLED)
    const char *GetBroadPhaseLayerName(BroadPhaseLayer layer) const override
    {
        return layer.GetValue() == 1 ? "moving" : "non-moving";
    }
#endif
};

class ObjectVsBroadPhase final : public ObjectVsBroadPhaseLayerFilter {
public:
    bool ShouldCollide(ObjectLayer layer, BroadPhaseLayer) const override { return layer != kGhost; }
};

class LayerPairs final : public ObjectLayerPairFilter {
public:
    bool ShouldCollide(ObjectLayer a, ObjectLayer b) const override
    {
        if (a > b)
            std::swap(a, b);
        return (a == kStatic && (b == kMoving || b == kMovingPairs)) || (a == kPinned && b == kMovingPairs) ||
               (a == kMovingPairs && b == kMovingPairs);
    }
};

// Jolt sizes its contact buffers (allocated from the temp allocator every
// step) by the limits given to Init: 16 contacts and body pairs a body, at
// least 1024, at most 65536; a step that needs more fails with Jolt's
// error code rather than growing. A contact constraint takes < 1 KiB of
// the temp allocator.
inline uint contact_limit(uint max_bodies) { return std::clamp(16u * max_bodies, 1024u, 65536u); }

// Jolt's allocator, factory and types: once a process, on the first world,
// released when the module is unloaded. A function-local static: its
// destructor is registered at its construction, after Jolt's own statics
// (the default material), so it runs before they are destroyed.
struct JoltRuntime {
    JoltRuntime()
    {
        RegisterDefaultAllocator();
        Factory::sInstance = new Factory();
        RegisterTypes();
    }
    ~JoltRuntime()
    {
        UnregisterTypes();
        delete Factory::sInstance;
        Factory::sInstance = nullptr;
    }
};

inline void ensure_runtime() { static JoltRuntime runtime; }

}  // namespace sbj

#endif
