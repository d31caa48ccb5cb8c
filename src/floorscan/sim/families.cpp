#include "floorscan/sim/families.h"

#include <functional>

#include "floorscan/core/error.h"
#include "floorscan/sim/presets.h"

namespace floorscan::sim {

namespace {

struct Entry {
    const char* name;
    const char* description;
    std::function<Layout(Dice&, const FamilyOptions&)> make;
};

const std::vector<Entry>& entries() {
    static const std::vector<Entry> kEntries = {
        {"open-plan",
         "one large living space with a partition stub, an island, a column or a half-height "
         "wall (one room)",
         [](Dice& d, const FamilyOptions&) { return open_plan_family(d); }},
        {"attic", "rooms under a gable roof: knee walls, sloped ceilings, sometimes a collar",
         [](Dice& d, const FamilyOptions&) { return attic_family(d); }},
        {"soffit", "a kitchen with wall cupboards, soffits above them and a bulkhead beam",
         [](Dice& d, const FamilyOptions&) { return soffit_family(d); }},
        {"built-ins", "a room with a run of tall units or wardrobes in front of a wall",
         [](Dice& d, const FamilyOptions&) { return built_ins_family(d); }},
        {"angled", "2-3 rooms of a convex outline with walls in 5 or more directions",
         [](Dice& d, const FamilyOptions&) { return angled_family(d); }},
        {"hall", "a hall 20-30 m long, columns, side rooms",
         [](Dice& d, const FamilyOptions&) { return hall_family(d); }},
        {"offices", "10-16 offices on both sides of a long corridor (--rooms 10 to 24)",
         [](Dice& d, const FamilyOptions& o) { return offices_family(d, o.rooms); }},
        {"stairs", "two storeys joined by a straight stair (marked in gt.json)",
         [](Dice& d, const FamilyOptions&) { return stairs_family(d); }},
        {"double-height", "a double-height living room beside two storeys, with a gallery",
         [](Dice& d, const FamilyOptions&) { return double_height_family(d); }},
        {"single-room",
         "one room with closed doors (leaves in recesses) and an open door onto unscanned space",
         [](Dice& d, const FamilyOptions&) { return single_room_family(d); }},
        {"apartment", "a random apartment of 2-6 rooms off a corridor (--rooms 1 to 12)",
         [](Dice& d, const FamilyOptions& o) {
             RandomApartmentOptions r;
             r.rooms = o.rooms > 0 ? o.rooms : d.integer(1, 5);
             r.seed = d.next() % 1000000007;
             return random_apartment(r);
         }},
    };
    return kEntries;
}

std::uint64_t name_hash(const std::string& name) {
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
    for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
    return h;
}

}  // namespace

void FamilyOptions::validate() const {
    if (rooms < 0 || rooms > 24) throw UsageError("sim", "", "--rooms", "expected 1 to 24 rooms");
}

std::vector<FamilyInfo> family_list() {
    std::vector<FamilyInfo> out;
    for (const auto& e : entries()) out.push_back({e.name, e.description});
    return out;
}

Layout family_layout(const std::string& name, const FamilyOptions& options) {
    options.validate();
    for (const auto& e : entries()) {
        if (name != e.name) continue;
        Dice dice(options.seed * 0x9e3779b97f4a7c15ULL ^ name_hash(name));
        Layout layout = e.make(dice, options);
        layout.name = name + "-seed-" + std::to_string(options.seed);
        validate_layout(layout, "family " + name);
        return layout;
    }
    std::string known;
    for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + std::string(e.name);
    throw UsageError("sim", "", "--family",
                     "unknown family \"" + name + "\" (known: " + known + ")");
}

Layout turned_and_moved(Layout layout, Dice& dice) {
    double angle = dice.uniform(0, 360);
    // One draw per statement: the order of a call's arguments is unspecified, and the same seed
    // must draw the same layout whatever the compiler.
    const double shift_y = dice.uniform(-20, 20);
    const double shift_x = dice.uniform(-20, 20);
    const Vec2 shift(shift_x, shift_y);
    transform_layout(layout, angle, shift);
    return layout;
}

Vec2 along_wall(const Vec2& a, const Vec2& b, double at) { return a + at * (b - a).normalized(); }

bool place_somewhere(LevelBuilder& b, Dice& dice, FurnitureKind kind, const Eigen::Vector3d& size,
                     const Eigen::AlignedBox2d& box, double max_rotation_deg) {
    for (int attempt = 0; attempt < 12; ++attempt) {
        const double y = dice.uniform(box.min().y(), box.max().y());
        const double x = dice.uniform(box.min().x(), box.max().x());
        const Vec2 c(x, y);
        double r = dice.uniform(-max_rotation_deg, max_rotation_deg);
        if (b.free_standing(kind, size, c, r)) return true;
    }
    return false;
}

}  // namespace floorscan::sim
