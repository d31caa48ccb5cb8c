#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/sim/builder.h"
#include "floorscan/sim/layout.h"

namespace floorscan::sim {

// Layout families: each draws a whole building of one kind from a seed, with exact ground truth,
// to measure the plan pipeline on the cases that break it (docs/simulate.md lists them). Every
// family turns and moves its layout by a random angle and offset.

struct FamilyInfo {
    std::string name;
    std::string description;
};

struct FamilyOptions {
    std::uint64_t seed = 1;
    int rooms = 0;  // families with a room count (apartment, offices): 0 draws it from the seed
    void validate() const;
};

std::vector<FamilyInfo> family_list();
// Throws UsageError naming the known families when `name` is not one of them.
Layout family_layout(const std::string& name, const FamilyOptions& options);

// The families (family_*.cpp); `dice` is seeded from the options' seed and the family's name.
Layout open_plan_family(Dice& dice);
Layout attic_family(Dice& dice);
Layout soffit_family(Dice& dice);
Layout built_ins_family(Dice& dice);
Layout angled_family(Dice& dice);
Layout hall_family(Dice& dice);
Layout offices_family(Dice& dice, int rooms);
Layout stairs_family(Dice& dice);
Layout double_height_family(Dice& dice);
Layout single_room_family(Dice& dice);

// Shared by the families: the layout turned by a random angle about the origin and shifted by up
// to 20 m.
Layout turned_and_moved(Layout layout, Dice& dice);
// The point `at` metres from `a` toward `b`.
Vec2 along_wall(const Vec2& a, const Vec2& b, double at);
// Places a free-standing item at a random centre within `box` (tries a few times); false when no
// place was free.
bool place_somewhere(LevelBuilder& b, Dice& dice, FurnitureKind kind, const Eigen::Vector3d& size,
                     const Eigen::AlignedBox2d& box, double max_rotation_deg);

}  // namespace floorscan::sim
