#include <cstdio>
#include <string>

#include "commands.h"
#include "floorscan/core/atomic_file.h"
#include "floorscan/core/log.h"
#include "floorscan/eval/evaluate.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/sim/roomplan.h"

namespace floorscan::app {

namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

void print_prf(const char* label, const eval::Prf& p) {
    std::printf("  %-26s %6.3f %6.3f %6.3f   (%d of %d found, %d predicted)\n", label,
                p.precision(), p.recall(), p.f1(), p.tp, p.ground_truth, p.predicted);
}

void print_tolerances(const char* what, const std::vector<eval::ToleranceScore>& scores) {
    for (const auto& s : scores) {
        const std::string label = log::str(what, " within ", s.tolerance_m * 100, " cm");
        print_prf(label.c_str(), s.prf);
    }
}

void print_error(const char* label, const eval::ErrorStats& e, double scale, const char* unit) {
    if (e.count == 0) {
        std::printf("  %-26s %10s %10s\n", label, "-", "-");
        return;
    }
    std::printf("  %-26s %8.2f %-2s %7.2f %-2s (%d)\n", label, e.mean() * scale, unit,
                e.max * scale, unit, e.count);
}

void print_table(const eval::EvalResult& r, const eval::EvalOptions& options) {
    const auto& t = r.gt_from_plan;
    std::printf("alignment: %s (rotation %.3f deg, translation %.3f %.3f m, z %.3f m)\n",
                eval::align_mode_name(r.alignment), t.angle_rad * kDegrees, t.translation.x(),
                t.translation.y(), t.z_offset);
    for (const auto& w : r.warnings) std::printf("warning: %s\n", w.c_str());
    std::printf("levels: plan %d, ground truth %d, matched %d, missed %d\n", r.plan_levels,
                r.gt_levels, r.matched_levels, r.gt_levels - r.matched_levels);
    if (r.up.known) {
        std::printf("up direction: %s (plan up %.1f deg from the ground truth's)\n",
                    r.up.verdict.c_str(), r.up.angle_deg);
        const auto& c = r.placement;
        if (c.known && c.misplaced) {
            std::printf(
                "placement: the plan is not where its frame says: its rooms fit %.2f m "
                "and %.1f deg away (summed IoU +%.2f)\n",
                c.offset_m, c.rotation_deg, c.fit_gain);
        }
        std::printf("\n");
    } else {
        std::printf("up direction: unknown (the files do not name the same input)\n\n");
    }
    const auto& s = r.overall;
    std::printf("  %-26s %6s %6s %6s\n", "", "P", "R", "F1");
    const std::string rooms = log::str("rooms (IoU >= ", options.room_iou_threshold, ")");
    print_prf(rooms.c_str(), s.rooms);
    if (r.levels.size() > 1) {
        for (const auto& level : r.levels) {
            const std::string label =
                "  level " +
                (level.gt_level.empty() ? "(plan) " + level.plan_level : level.gt_level);
            print_prf(label.c_str(), level.scores.rooms);
        }
    }
    print_tolerances("corners", s.corners);
    print_tolerances("wall ends", s.wall_endpoints);
    print_prf("doors", s.doors.prf);
    print_prf("windows", s.windows.prf);
    if (s.other_openings.prf.predicted || s.other_openings.prf.ground_truth) {
        print_prf("other openings", s.other_openings.prf);
    }
    std::printf("\n  %-26s %11s %10s\n", "errors of matched items", "mean", "max");
    print_error("room width", s.width_error, 100, "%");
    print_error("room length", s.length_error, 100, "%");
    print_error("room area", s.area_error, 100, "%");
    print_error("ceiling height", s.ceiling_error_m, 100, "cm");
    print_error("door width", s.doors.width_error_m, 100, "cm");
    print_error("window width", s.windows.width_error_m, 100, "cm");
    std::printf("\n  walls: plan %d, ground truth %d; spurious walls shorter than %.2f m: %d\n",
                s.plan_walls, s.gt_walls, options.short_wall_m, s.spurious_short_walls);
    const auto& f = s.floor;
    std::printf("  floor coverage: %.3f (%.2f of %.2f m2 of ground-truth floor in a plan room)\n",
                f.coverage(), f.covered_m2, f.gt_floor_m2);
    std::printf(
        "  room overlap: %.2f m2 (%.2f %% of the ground-truth floor) in two or more rooms\n",
        f.overlap_m2, 100 * f.overlap_share());
    std::printf("  plan rooms merging ground-truth rooms: %d; ground-truth rooms split: %d\n",
                f.merging_rooms, f.split_rooms);
    if (f.stair_rooms) std::printf("  plan rooms on stairs: %d\n", f.stair_rooms);
}

}  // namespace

void define_eval(CLI::App& sub, Action& run) {
    struct Args {
        std::string plan;
        std::string gt;
        std::string output;
        std::string align = "auto";
        bool json = false;
        eval::EvalOptions options;
    };
    auto args = std::make_shared<Args>();
    sub.add_option("PLAN", args->plan, "plan.json to score")->required();
    sub.add_option(
           "GT", args->gt,
           "Ground truth: gt.json from floorscan simulate, or an Apple RoomPlan capture (JSON)")
        ->required();
    sub.add_option("-o,--output", args->output, "Write the scores as JSON to this file");
    sub.add_option("--align", args->align,
                   "auto (frames when both files name the same input, else fit), frames, fit, none")
        ->capture_default_str();
    sub.add_flag("--json", args->json, "Print the JSON on stdout instead of the table");
    sub.add_option("--iou", args->options.room_iou_threshold, "Room IoU needed for a match")
        ->capture_default_str();
    sub.add_option("--opening-tolerance", args->options.opening_center_tolerance_m,
                   "Door/window centre distance for a match (m)")
        ->capture_default_str();
    run = [args] {
        args->options.align = eval::align_mode_from_name(args->align);
        args->options.validate();
        const model::FloorPlan plan = model::load_plan(args->plan);
        // An Apple RoomPlan capture is ground truth as its simulated layout has it.
        eval::check_sizes(plan, args->plan, args->options);
        const model::FloorPlan gt = sim::is_roomplan_file(args->gt)
                                        ? sim::roomplan_ground_truth(args->gt)
                                        : model::load_plan(args->gt);
        eval::check_sizes(gt, args->gt, args->options);
        const eval::EvalResult result = eval::evaluate(plan, gt, args->options);
        nlohmann::json j = eval::to_json(result);
        j["plan"] = args->plan;
        j["ground_truth"] = args->gt;
        const std::string text = j.dump(2) + "\n";
        if (!args->output.empty()) write_file_atomic(args->output, text);
        if (args->json) {
            std::fwrite(text.data(), 1, text.size(), stdout);
        } else {
            print_table(result, args->options);
        }
        return 0;
    };
}

}  // namespace floorscan::app
