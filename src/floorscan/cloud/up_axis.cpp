#include "floorscan/cloud/up_axis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unordered_set>
#include <vector>

#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/up_doors.h"
#include "floorscan/cloud/up_modes.h"
#include "floorscan/cloud/up_profile.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::cloud {

namespace {

constexpr double kVoxel = 0.05;     // m, area weighting: one point per 5 cm voxel
constexpr double kMinStorey = 1.5;  // m, floor and ceiling are at least this far apart
constexpr double kSnapDeg = 3;      // a direction this close to a file axis is that axis
constexpr double kGridDeg =
    12;  // normals within this of across (or kAlongDeg of along): on the grid
constexpr double kOffGridWeight = 6;  // axis score factor exp(-weight * off-grid share)
constexpr double kAlongDeg = 20;      // normals this close: surfaces facing along (sloped too)
// Normals up to kSlopeDeg from the direction may be pitched roofs over attic rooms and lofts
// (pitches of 25-50 degrees): they count as this share of an off-grid normal.
constexpr double kSlopeDeg = 55, kSlopedOffShare = 0.25;
constexpr std::size_t kMaxModes = 6;
// Points kept (every n-th) before the 5 cm voxels. On the 10 M-point demo (2.57 M points after
// the plan's 1.5 cm grid) every third point occupies 233 k of the 301 k voxels that all of them
// do, with the same axis and peaks.
constexpr std::size_t kMaxInput = 1000000;
// Sign evidence: weights of the cues and the bands they look at.
constexpr double kOrientedWeight = 3;
constexpr double kThinWeight = 2;
constexpr double kClutterWeight = 1;
constexpr double kDoorWeight = 2;
constexpr double kHeadWeight = 1.5;
constexpr double kHeadReach = 0.6;  // m, door and window heads stand 0.3-0.6 m below a ceiling
// m, a plane's own depth: its noise and the layers of a voxel map (8 cm voxels in a tilted
// frame) reach this far from it, in sparse patches that look like strips.
constexpr double kPlaneDepth = 0.2;
constexpr double kStepClearance = 0.08;  // m, a first tread stands at least this over a floor
constexpr double kFurnitureReach = 1.2;  // m, table tops and seats stand this high at most
constexpr double kClutterGap = 0.15, kClutterDepth = 0.9;  // m
constexpr double kMinSpace = 1.8;                          // m, a storey between two planes
constexpr double kSpacePlaneShare = 0.3;  // of the strongest plane: floors and ceilings, no tables
constexpr double kAmbiguous = 0.5;        // sign evidence below: a guess
constexpr double kEncloseMargin = 0.3;    // m, beyond a floor or ceiling: its noise and fittings
constexpr double kMinStoreyStack = 2.1, kMaxStoreyStack = 4.5;  // m, storeys that stack
constexpr double kMaxSlab = 0.6;                                // m, a slab between storeys

std::string fmt(double v, const char* f = "%.2f") {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string axis_name(const Vec3d& d) {
    for (int a = 0; a < 3; ++a) {
        if (std::abs(std::abs(d[a]) - 1.0) < 1e-9) {
            return std::string(d[a] > 0 ? "+" : "-") + "xyz"[a];
        }
    }
    return fmt(d.x(), "%.4f") + "," + fmt(d.y(), "%.4f") + "," + fmt(d.z(), "%.4f");
}

// A file axis when `d` lies within kSnapDeg of one, else `d`.
Vec3d snapped(const Vec3d& d) {
    for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) > std::cos(kSnapDeg * M_PI / 180)) {
            Vec3d axis = Vec3d::Zero();
            axis[a] = d[a] > 0 ? 1 : -1;
            return axis;
        }
    }
    return d.normalized();
}

struct AxisReading {
    Vec3d direction = Vec3d::UnitZ();  // sign not yet decided
    HeightProfile profile;
    std::vector<Plane> planes;
    PlanePair pair;
    double off_grid = 0;    // share of the normals neither along nor across the direction
    double along = 0;       // share of the normals within kAlongDeg of the direction
    double separation = 0;  // m, between the pair's planes, else the points' extent
    double doors_m = 0;     // m, total width of doorway-shaped gaps on the walls across it
    double enclosed = 0;    // share of the points the floor and ceiling (or storeys) enclose
    double score = 0;
};

AxisReading read_axis(const PointCloud& sample, const Vec3d& direction, double z_factor) {
    AxisReading r;
    r.direction = direction;
    r.profile = height_profile(sample, direction);
    r.planes = profile_planes(r.profile);
    r.pair = floor_ceiling_pair(r.planes, kMinStorey);
    const double sin_grid = std::sin(kGridDeg * M_PI / 180);
    const Vec3f d = direction.cast<float>();
    const double cos_along = std::cos(kAlongDeg * M_PI / 180);
    const double cos_slope = std::cos(kSlopeDeg * M_PI / 180);
    double off = 0, along = 0, total = 0;
    for (const auto& n : sample.normals) {
        const float len = n.norm();
        if (!(len > 0.5f)) continue;
        total += 1;
        const double c = std::abs(n.dot(d)) / len;
        // Sloped ceilings and ramps lean up to kAlongDeg: along, not off the grid.
        if (c >= cos_along) {
            along += 1;
        } else if (c >= cos_slope) {
            off += kSlopedOffShare;
        } else if (c > sin_grid) {
            off += 1;
        }
    }
    r.off_grid = total > 0 ? off / total : 0.0;
    r.along = total > 0 ? along / total : 0.0;
    // Floors and ceilings, sloped ones too, face along up: the planes and the surface facing
    // that way, if they are a storey apart.
    const double planes = r.pair.found ? r.pair.low.strength + r.pair.high.strength
                                       : (r.planes.empty() ? 0.0 : r.planes.front().strength);
    r.separation = r.pair.found ? r.pair.high.t - r.pair.low.t : profile_extent(r.profile);
    r.score = (planes + r.along) * storey_likelihood(r.separation) *
              std::exp(-kOffGridWeight * r.off_grid);
    if (std::abs(direction.z()) > 0.999) r.score *= z_factor;
    return r;
}

// Candidate up directions: the common normal directions, each snapped to a file axis when close,
// and the file axes themselves.
std::vector<Vec3d> candidates(const std::vector<NormalMode>& modes) {
    std::vector<Vec3d> out = {Vec3d::UnitX(), Vec3d::UnitY(), Vec3d::UnitZ()};
    for (const auto& m : modes) {
        const Vec3d d = snapped(m.direction);
        bool known = false;
        for (const auto& c : out) known = known || std::abs(c.dot(d)) > 0.9999;
        if (!known) out.push_back(d);
    }
    return out;
}

// One cue for the sign: > 0 when it says the direction points up (the lower plane is a floor).
struct Cue {
    double value = 0;  // weighted lean
    std::string why;
};

double lean(double low, double high) { return low + high > 0 ? (low - high) / (low + high) : 0; }

// The storeys' spaces between consecutive planes of the profile at least kMinSpace apart
// (or the floor-ceiling pair when there are none).
std::vector<std::pair<double, double>> spaces_of(const AxisReading& r) {
    std::vector<double> ts;
    const double strongest = r.planes.empty() ? 0.0 : r.planes.front().strength;
    for (const auto& p : r.planes) {
        if (p.strength >= kSpacePlaneShare * strongest) ts.push_back(p.t);
    }
    std::sort(ts.begin(), ts.end());
    std::vector<std::pair<double, double>> out;
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
        if (ts[i + 1] - ts[i] >= kMinSpace) out.emplace_back(ts[i], ts[i + 1]);
    }
    if (out.empty() && r.pair.found) out.emplace_back(r.pair.low.t, r.pair.high.t);
    return out;
}

// The shape of the horizontal surface around each horizontal point (`t` along up, `x`, `y`
// across it), in its own layer: broad when there is surface 0.2-0.3 m away on every side (four
// directions a right angle apart), a strip when there is on two opposite sides and none on the
// two across (along the grid or diagonally). Table tops, seats, beds and counters are broad; the
// undersides of door and window heads, and sills, are strips a wall deep.
enum class Patch { kBroad, kStrip, kOther };
std::vector<Patch> surface_patches(const std::vector<Vec3d>& points_txy) {
    constexpr double kCell = 0.1, kLayer = 0.05;  // m
    constexpr int kReach = 2;                     // cells: 0.2-0.3 m
    auto key = [](long long t, long long x, long long y) {
        return (t * 73856093LL) ^ (x * 19349663LL) ^ (y * 83492791LL);
    };
    std::unordered_set<long long> occupied;
    std::vector<std::array<long long, 3>> cells(points_txy.size());
    for (std::size_t i = 0; i < points_txy.size(); ++i) {
        const Vec3d& p = points_txy[i];
        cells[i] = {std::llround(p.x() / kLayer), static_cast<long long>(std::floor(p.y() / kCell)),
                    static_cast<long long>(std::floor(p.z() / kCell))};
        occupied.insert(key(cells[i][0], cells[i][1], cells[i][2]));
    }
    auto seen = [&](const std::array<long long, 3>& c, long long dx, long long dy) {
        for (long long dt = -1; dt <= 1; ++dt) {
            for (long long r = kReach; r <= kReach + 1; ++r) {
                if (occupied.count(key(c[0] + dt, c[1] + r * dx, c[2] + r * dy))) return true;
            }
        }
        return false;
    };
    std::vector<Patch> out(points_txy.size(), Patch::kOther);
    for (std::size_t i = 0; i < points_txy.size(); ++i) {
        const auto& c = cells[i];
        const bool e = seen(c, 1, 0), w = seen(c, -1, 0), n = seen(c, 0, 1), s = seen(c, 0, -1);
        const bool ne = seen(c, 1, 1), sw = seen(c, -1, -1), nw = seen(c, -1, 1),
                   se = seen(c, 1, -1);
        if (e && w && n && s) {
            out[i] = Patch::kBroad;
        } else if ((e && w && !n && !s) || (n && s && !e && !w) || (ne && sw && !nw && !se) ||
                   (nw && se && !ne && !sw)) {
            out[i] = Patch::kStrip;
        }
    }
    return out;
}

// The share of the points between two heights (and kEncloseMargin beyond them).
double share_within(const HeightProfile& p, double low_t, double high_t) {
    const std::ptrdiff_t a = std::max<std::ptrdiff_t>(0, p.index(low_t - kEncloseMargin));
    const std::ptrdiff_t b = std::min(p.size() - 1, p.index(high_t + kEncloseMargin));
    double in = 0;
    for (std::ptrdiff_t i = a; i <= b; ++i) in += p.all[static_cast<std::size_t>(i)];
    return p.all_total > 0 ? in / p.all_total : 0.0;
}

// A storey's floor and ceiling enclose it: nothing lies below the floor or above the ceiling but
// further storeys, stacked over slabs. The share of the points between the floor-ceiling pair, or
// within a stack of storey-high spaces (kMinStoreyStack-kMaxStoreyStack) each joined to the next by
// a slab (at most kMaxSlab): about all of them along the true up; along a wall's normal, a pair of
// walls encloses one room of several, and rooms of different widths do not stack over slabs.
// Without a pair there is nothing to weigh: 1.
double enclosure(const AxisReading& r) {
    if (!r.pair.found) return 1;
    double best = share_within(r.profile, r.pair.low.t, r.pair.high.t);
    const auto spaces = spaces_of(r);
    auto storey = [](const std::pair<double, double>& s) {
        return s.second - s.first >= kMinStoreyStack && s.second - s.first <= kMaxStoreyStack;
    };
    for (std::size_t i = 0; i < spaces.size(); ++i) {
        if (!storey(spaces[i])) continue;
        std::size_t j = i;
        while (j + 1 < spaces.size() && storey(spaces[j + 1]) &&
               spaces[j + 1].first - spaces[j].second <= kMaxSlab)
            ++j;
        best = std::max(best, share_within(r.profile, spaces[i].first, spaces[j].second));
    }
    return best;
}

// Oriented normals (a mesh's winding, a file's normals): the horizontal surfaces between the
// planes other than narrow strips (furniture tops and seats, seen whole or in part; strips are door
// and window heads, which face as the ceiling) face the same way as the floor and the opposite way
// to the ceiling, whichever way the file winds its faces.
Cue oriented_cue(const PointCloud& sample, const std::vector<Vec3f>& oriented, const Vec3d& u,
                 const std::vector<std::pair<double, double>>& spaces) {
    Cue cue;
    if (oriented.empty()) return cue;
    const Vec3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    double agree = 0, count = 0;
    for (const auto& [a, b] : spaces) {
        double low = 0, high = 0;
        std::vector<Vec3d> inside_txy;
        std::vector<double> inside_sign;
        for (std::size_t i = 0; i < sample.size(); ++i) {
            const double len = oriented[i].norm();
            if (!(len > 0.3)) continue;
            const double c = oriented[i].cast<double>().dot(u) / len;
            if (std::abs(c) < 0.9) continue;
            const Vec3d p = sample.positions[i].cast<double>();
            const double t = p.dot(u);
            const double s = c > 0 ? 1.0 : -1.0;
            if (std::abs(t - a) < 0.06) low += s;
            if (std::abs(t - b) < 0.06) high += s;
            if (t > a + 0.25 && t < b - 0.25) {
                inside_txy.emplace_back(t, p.dot(e1), p.dot(e2));
                inside_sign.push_back(s);
            }
        }
        const std::vector<Patch> patches = surface_patches(inside_txy);
        double inside = 0, n_inside = 0;
        for (std::size_t k = 0; k < patches.size(); ++k) {
            if (patches[k] != Patch::kStrip) inside += inside_sign[k], n_inside += 1;
        }
        // Floor and ceiling must face each other (or away from each other) for the test to hold.
        if (low * high >= 0 || n_inside < 20) continue;
        agree += inside * (low > 0 ? 1.0 : -1.0);
        count += n_inside;
    }
    if (count == 0) return cue;
    const double consistency = agree / count;  // +1: every surface faces as the lower plane
    cue.value = kOrientedWeight * consistency * std::min(1.0, count / 200.0);
    cue.why = "oriented normals: " + fmt(100 * std::abs(consistency), "%.0f") +
              "% of the horizontal surfaces between the planes (no strips) lean to face as the " +
              (consistency > 0 ? "lower" : "upper") + " plane";
    return cue;
}

// Whether each point (t along up, x, y across it) has horizontal surface 0.1-0.3 m above or below
// it within 0.4 m across (among `surface_txy`): a step of a flight of stairs, which is a stack of
// treads; nothing stands that close over or under a door or window head (the wall above, the
// opening below).
std::vector<bool> stacked_steps(const std::vector<Vec3d>& points_txy,
                                const std::vector<Vec3d>& surface_txy) {
    constexpr double kCell = 0.1, kLayer = 0.05;           // m
    constexpr int kMinRise = 2, kMaxRise = 6, kReach = 4;  // layers (0.1-0.3 m), cells (0.4 m)
    auto key = [](long long t, long long x, long long y) {
        return (t * 73856093LL) ^ (x * 19349663LL) ^ (y * 83492791LL);
    };
    auto cell = [&](const Vec3d& p) {
        return std::array<long long, 3>{std::llround(p.x() / kLayer),
                                        static_cast<long long>(std::floor(p.y() / kCell)),
                                        static_cast<long long>(std::floor(p.z() / kCell))};
    };
    std::unordered_set<long long> occupied;
    for (const auto& p : surface_txy) {
        const auto c = cell(p);
        occupied.insert(key(c[0], c[1], c[2]));
    }
    std::vector<bool> out(points_txy.size(), false);
    for (std::size_t i = 0; i < points_txy.size(); ++i) {
        const auto c = cell(points_txy[i]);
        for (int rise = kMinRise; rise <= kMaxRise && !out[i]; ++rise) {
            for (int side : {-1, 1}) {
                for (int dx = -kReach; dx <= kReach && !out[i]; ++dx) {
                    for (int dy = -kReach; dy <= kReach && !out[i]; ++dy) {
                        out[i] = occupied.count(key(c[0] + side * rise, c[1] + dx, c[2] + dy)) > 0;
                    }
                }
            }
        }
    }
    return out;
}

// Narrow horizontal strips a wall deep (the undersides of door and window heads) stand within
// kHeadReach of the ceiling; nothing that narrow lies that close above a floor (sills stand
// 0.8 m or more above it, furniture is broad, stair treads are stacked steps).
Cue head_cue(const PointCloud& sample, const Vec3d& u,
             const std::vector<std::pair<double, double>>& spaces) {
    const Vec3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
    double low = 0, high = 0;
    for (const auto& [a, b] : spaces) {
        std::vector<Vec3d> inside_txy, surface_txy;
        for (std::size_t i = 0; i < sample.size(); ++i) {
            const double len = sample.normals[i].norm();
            if (!(len > 0.5) || std::abs(sample.normals[i].cast<double>().dot(u)) < 0.9 * len)
                continue;
            const Vec3d p = sample.positions[i].cast<double>();
            const double t = p.dot(u);
            const Vec3d txy(t, p.dot(e1), p.dot(e2));
            if (t > a + kPlaneDepth && t < b - kPlaneDepth) inside_txy.push_back(txy);
            if (t > a + kStepClearance && t < b - kStepClearance) surface_txy.push_back(txy);
        }
        const std::vector<Patch> patches = surface_patches(inside_txy);
        std::vector<Vec3d> strips_txy;
        for (std::size_t k = 0; k < patches.size(); ++k) {
            const double t = inside_txy[k].x();
            if (patches[k] == Patch::kStrip && (t < a + kHeadReach || t > b - kHeadReach))
                strips_txy.push_back(inside_txy[k]);
        }
        const std::vector<bool> steps = stacked_steps(strips_txy, surface_txy);
        for (std::size_t k = 0; k < strips_txy.size(); ++k) {
            if (steps[k]) continue;
            (strips_txy[k].x() < a + kHeadReach ? low : high) += 1;
        }
    }
    Cue cue;
    // Heads near the upper plane say the lower one is the floor.
    cue.value = kHeadWeight * lean(high, low) * std::min(1.0, (low + high) / 50.0);
    cue.why = "narrow horizontal strips (door and window heads; no stair treads) within " +
              fmt(kHeadReach, "%.1f") + " m of the lower plane " + fmt(low, "%.0f") +
              ", of the upper " + fmt(high, "%.0f");
    return cue;
}

Cue thin_cue(const AxisReading& r, const std::vector<std::pair<double, double>>& spaces) {
    double low = 0, high = 0;
    for (const auto& [a, b] : spaces) {
        const ThinSurfaces thin = thin_surfaces(r.profile, a, b, kFurnitureReach);
        low += thin.near_low;
        high += thin.near_high;
    }
    Cue cue;
    cue.value = kThinWeight * lean(low, high) * std::min(1.0, (low + high) / 0.02);
    cue.why = "thin horizontal surfaces (tables, seats) within " + fmt(kFurnitureReach, "%.1f") +
              " m of the lower plane " + fmt(100 * low, "%.1f") + "%, of the upper " +
              fmt(100 * high, "%.1f") + "%";
    return cue;
}

Cue clutter_cue(const AxisReading& r, const std::vector<std::pair<double, double>>& spaces) {
    double low = 0, high = 0;
    for (const auto& [a, b] : spaces) {
        const Clutter c = clutter_near(r.profile, a, b, kClutterGap, kClutterDepth);
        low += c.near_low;
        high += c.near_high;
    }
    Cue cue;
    cue.value = kClutterWeight * std::clamp(4 * lean(low, high), -1.0, 1.0);
    cue.why = "surface within " + fmt(kClutterGap + kClutterDepth, "%.2f") +
              " m of the lower plane " + fmt(100 * low, "%.1f") + "%, of the upper " +
              fmt(100 * high, "%.1f") + "%";
    return cue;
}

// The wall directions across `u` among the common normal directions, made exactly horizontal.
std::vector<Vec3d> walls_across(const std::vector<NormalMode>& modes, const Vec3d& u) {
    std::vector<Vec3d> out;
    for (const auto& m : modes) {
        const Vec3d w = m.direction - m.direction.dot(u) * u;
        if (w.norm() > std::cos(10 * M_PI / 180)) out.push_back(w.normalized());
    }
    return out;
}

Cue door_cue(const PointCloud& sample, const Vec3d& u, const std::vector<NormalMode>& modes,
             const std::vector<std::pair<double, double>>& spaces) {
    DoorGaps gaps;
    const std::vector<Vec3d> walls = walls_across(modes, u);
    for (const auto& [a, b] : spaces) {
        const DoorGaps g = door_gaps(sample, u, a, b, walls);
        gaps.from_low_m += g.from_low_m;
        gaps.from_high_m += g.from_high_m;
    }
    Cue cue;
    const double seen = gaps.from_low_m + gaps.from_high_m;
    cue.value = kDoorWeight * lean(gaps.from_low_m, gaps.from_high_m) * std::min(1.0, seen / 0.8);
    cue.why = "doorways (gaps 0.6-1.6 m wide, 1.6-2.4 m high, jambs beside) " +
              fmt(gaps.from_low_m, "%.1f") + " m from the lower plane, " +
              fmt(gaps.from_high_m, "%.1f") + " m from the upper";
    return cue;
}

// Doorways are taller than wide and stand on a floor: across a wrong axis the same gaps are
// wider than tall and no door. Close calls between axes go to the one whose walls have doorways:
// 0.8 m of them doubles an axis' score (a tilted apartment's coarse mesh whose rooms are about as
// wide as tall scores the wrong axis 1.8 times the right one on its planes alone).
void weigh_doorways(const PointCloud& sample, const std::vector<NormalMode>& modes,
                    std::vector<AxisReading>& readings) {
    constexpr std::size_t kContenders = 3;
    constexpr double kClose = 0.5;                    // of the best score: a contender
    constexpr double kBonus = 1.0, kFullDoors = 0.8;  // score factor up to 1 + kBonus, at 0.8 m
    const double best = readings.empty() ? 0.0 : readings.front().score;
    for (std::size_t i = 0; i < std::min(kContenders, readings.size()); ++i) {
        AxisReading& r = readings[i];
        if (!(r.score >= kClose * best) || best <= 0) continue;
        const std::vector<Vec3d> walls = walls_across(modes, r.direction);
        for (const auto& [a, b] : spaces_of(r)) {
            const DoorGaps g = door_gaps(sample, r.direction, a, b, walls);
            r.doors_m += g.from_low_m + g.from_high_m;
        }
        r.score *= 1 + kBonus * std::min(1.0, r.doors_m / kFullDoors);
    }
    std::sort(readings.begin(), readings.end(),
              [](const AxisReading& a, const AxisReading& b) { return a.score > b.score; });
}

PointCloud area_sample(const PointCloud& cloud) {
    PointCloud sample;
    if (cloud.size() > kMaxInput) {
        const std::size_t step = cloud.size() / kMaxInput + 1;
        sample.origin = cloud.origin;
        for (std::size_t i = 0; i < cloud.size(); i += step) sample.push_back_from(cloud, i);
        return voxel_downsample(sample, kVoxel);
    }
    return voxel_downsample(cloud, kVoxel);
}

std::string cue_text(const Cue& c) { return c.why + " (" + fmt(c.value, "%+.2f") + ")"; }

}  // namespace

Eigen::Matrix3d up_rotation(const Vec3d& up) {
    if (!(up.norm() > 0) || !up.allFinite()) {
        throw UsageError("cloud", "", "", "the up vector must be finite and non-zero");
    }
    const Vec3d u = up.normalized();
    if (u.z() < -1 + 1e-12) return up_rotation(std::string("-z"));
    return Eigen::Quaterniond::FromTwoVectors(u, Vec3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d up_rotation(const std::string& axis) {
    Eigen::Matrix3d r;
    if (axis == "+z") {
        r.setIdentity();
    } else if (axis == "-z") {
        r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    } else if (axis == "+y") {
        r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    } else if (axis == "-y") {
        r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    } else if (axis == "+x") {
        r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    } else if (axis == "-x") {
        r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    } else {
        std::istringstream in(axis);
        Vec3d v;
        char c1 = 0, c2 = 0;
        if (in >> v.x() >> c1 >> v.y() >> c2 >> v.z() && c1 == ',' && c2 == ',' &&
            (in >> std::ws).eof()) {
            return up_rotation(v);
        }
        throw UsageError("cloud", "", "",
                         "unknown up direction '" + axis +
                             "' (expected +x, -x, +y, -y, +z, -z, a vector x,y,z or auto)");
    }
    return r;
}

UpGuess detect_up_axis(const PointCloud& cloud, const UpPrior& prior) {
    UpGuess g;
    if (cloud.size() < 10) {
        g.evidence = "too few points: assuming +z";
        return g;
    }
    // Voxels, not points, weigh surfaces by area, not by how near the sensor was.
    PointCloud sample = area_sample(cloud);
    const std::vector<Vec3f> oriented = sample.normals;  // the file's own, if any
    NormalOptions normal_options;
    normal_options.radius = 3 * kVoxel;
    normal_options.min_neighbors = 6;
    normal_options.sparse_radius = 8 * kVoxel;
    normal_options.lattice_k = 0;  // what the up readings were measured with (bench/accuracy)
    normal_options.share_cube = 0;
    estimate_normals(sample, normal_options);

    const std::vector<NormalMode> modes = normal_modes(sample.normals, kMaxModes);
    const std::vector<Vec3d> directions = candidates(modes);
    std::vector<AxisReading> readings(directions.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t i = 0; i < directions.size(); ++i)
        readings[i] = read_axis(sample, directions[i], prior.z_axis_factor);
    for (auto& r : readings) {
        r.enclosed = enclosure(r);
        r.score *= r.enclosed * r.enclosed;
    }
    std::sort(readings.begin(), readings.end(),
              [](const AxisReading& a, const AxisReading& b) { return a.score > b.score; });
    weigh_doorways(sample, modes, readings);
    for (const auto& r : readings) {
        log::verbose(log::str(
            "  up candidate ", axis_name(r.direction), ": score ", fmt(r.score, "%.3f"),
            ", planes ",
            r.pair.found ? fmt(r.pair.low.strength + r.pair.high.strength, "%.3f") : "none",
            ", along ", fmt(r.along, "%.3f"), ", separation ", fmt(r.separation), " m, off-grid ",
            fmt(r.off_grid, "%.3f"), ", doorways ", fmt(r.doors_m, "%.1f"), " m, enclosing ",
            fmt(100 * r.enclosed, "%.0f"), "%"));
    }
    const AxisReading& best = readings.front();
    const double runner_up = readings.size() > 1 ? readings[1].score : 0.0;
    const double axis_margin = best.score > 0 ? 1 - runner_up / best.score : 0.0;

    const auto spaces = spaces_of(best);
    const Vec3d u = best.direction;
    Cue cues[5] = {oriented_cue(sample, oriented, u, spaces), thin_cue(best, spaces),
                   clutter_cue(best, spaces), door_cue(sample, u, modes, spaces),
                   head_cue(sample, u, spaces)};
    Cue prior_cue{0.0, prior.why};
    if (std::abs(u.z()) > 0.9) prior_cue.value = prior.z_sign * (u.z() > 0 ? 1 : -1);
    if (std::abs(u.y()) > 0.9) prior_cue.value = prior.y_sign * (u.y() > 0 ? 1 : -1);
    double total = prior_cue.value;
    for (const auto& c : cues) total += c.value;
    const bool positive = total >= 0;

    g.direction = positive ? u : Vec3d(-u);
    g.axis = axis_name(g.direction);
    g.rotation = up_rotation(g.direction);
    const double origin_t = sample.origin.dot(u);
    if (best.pair.found) {
        const double low = best.pair.low.t + origin_t, high = best.pair.high.t + origin_t;
        g.floor_at = positive ? low : -high;
        g.ceiling_at = positive ? high : -low;
        g.peak_fraction = best.pair.low.strength + best.pair.high.strength;
    }
    for (const auto& [a, b] : spaces) {
        if (g.storey_height == 0 || b - a < g.storey_height) g.storey_height = b - a;
    }
    g.doorways_m = best.doors_m;
    const double sign_confidence = std::min(1.0, std::abs(total) / (2 * kAmbiguous));
    g.confidence = std::min(std::min(1.0, 3 * axis_margin), sign_confidence);
    g.ambiguous = std::abs(total) < kAmbiguous || axis_margin < 0.15;

    std::string evidence = "floor/ceiling planes along " + g.axis + " at " + fmt(g.floor_at) +
                           " and " + fmt(g.ceiling_at) + " m holding " +
                           fmt(100 * g.peak_fraction, "%.1f") + "% of the surface; ";
    evidence += "axis score " + fmt(best.score, "%.3f") + " (" + fmt(100 * best.off_grid, "%.0f") +
                "% of the normals off its grid) against " + fmt(runner_up, "%.3f") + " for " +
                (readings.size() > 1 ? axis_name(readings[1].direction) : std::string("none")) +
                "; sign " + fmt(total, "%+.2f") + " from ";
    for (const auto& c : cues) {
        if (!c.why.empty()) evidence += cue_text(c) + ", ";
    }
    evidence += "prior: " + cue_text(prior_cue);
    evidence += "; confidence " + fmt(g.confidence);
    g.evidence = evidence;
    return g;
}

}  // namespace floorscan::cloud
