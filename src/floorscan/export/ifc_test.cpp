#include "floorscan/export/ifc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/export/ifc_step.h"
#include "support/sample_plans.h"
#include "support/test_support.h"

namespace floorscan::exporter {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;

// A STEP physical file read back: each instance's type and top-level attributes as text.
struct Instance {
    std::string type;
    std::vector<std::string> args;
};

std::vector<std::string> split_args(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    int depth = 0;
    bool quoted = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (quoted) {
            cur += c;
            if (c == '\'' && (i + 1 >= s.size() || s[i + 1] != '\''))
                quoted = false;
            else if (c == '\'')
                cur += s[++i];
            continue;
        }
        if (c == '\'') quoted = true;
        if (c == '(') ++depth;
        if (c == ')') --depth;
        if (c == ',' && depth == 0) {
            out.push_back(cur);
            cur.clear();
            continue;
        }
        cur += c;
    }
    out.push_back(cur);
    return out;
}

struct Step {
    std::map<int, Instance> instances;
    std::string header;
    std::vector<int> of(const std::string& type) const {
        std::vector<int> ids;
        for (const auto& [id, inst] : instances) {
            if (inst.type == type) ids.push_back(id);
        }
        return ids;
    }
    const Instance& at(const std::string& ref) const {
        return instances.at(std::stoi(ref.substr(1)));
    }
};

Step parse(const std::string& text) {
    Step step;
    EXPECT_EQ(text.rfind("ISO-10303-21;\nHEADER;\n", 0), 0u);
    EXPECT_NE(text.find("ENDSEC;\nEND-ISO-10303-21;\n"), std::string::npos);
    const auto data = text.find("DATA;\n");
    step.header = text.substr(0, data);
    static const std::regex line(R"(^#(\d+)=([A-Z0-9]+)\((.*)\);$)");
    std::size_t pos = data + 6;
    while (pos < text.size()) {
        const auto end = text.find('\n', pos);
        const std::string l = text.substr(pos, end - pos);
        pos = end + 1;
        if (l == "ENDSEC;") break;
        std::smatch m;
        EXPECT_TRUE(std::regex_match(l, m, line)) << l;
        if (m.empty()) continue;
        step.instances[std::stoi(m[1])] = {m[2], split_args(m[3])};
    }
    // Every reference resolves.
    static const std::regex reference(R"(#(\d+))");
    for (const auto& [id, inst] : step.instances) {
        for (const auto& a : inst.args) {
            for (std::sregex_iterator it(a.begin(), a.end(), reference), e; it != e; ++it) {
                EXPECT_TRUE(step.instances.count(std::stoi((*it)[1]))) << "#" << id << " " << a;
            }
        }
    }
    return step;
}

std::string unquote(const std::string& s) { return s.size() >= 2 ? s.substr(1, s.size() - 2) : s; }

// Base quantities by the related element: name -> value.
std::map<int, std::map<std::string, double>> quantities(const Step& step) {
    std::map<int, std::map<std::string, double>> out;
    for (int rel : step.of("IFCRELDEFINESBYPROPERTIES")) {
        const Instance& r = step.instances.at(rel);
        const Instance& set = step.at(r.args[5]);
        if (set.type != "IFCELEMENTQUANTITY") continue;
        const std::string list = set.args[5];
        std::map<std::string, double> values;
        for (const auto& q : split_args(list.substr(1, list.size() - 2))) {
            const Instance& quantity = step.at(q);
            values[unquote(quantity.args[0])] = std::stod(quantity.args[3]);
        }
        const std::string related = r.args[4];
        out[std::stoi(related.substr(2))] = values;
    }
    return out;
}

std::string write(const model::FloorPlan& plan, const std::string& name,
                  const IfcOptions& options = {}) {
    const std::string path = temp_dir("ifc") + "/" + name;
    write_ifc(plan, path, options);
    return read_text(path);
}

TEST(Ifc, RectangularRoomHasEveryElementWithItsQuantities) {
    const std::string text = write(test_plans::rectangular_room(), "room.ifc");
    const Step step = parse(text);
    EXPECT_NE(step.header.find("FILE_SCHEMA(('IFC4'));"), std::string::npos);
    EXPECT_NE(step.header.find("'1970-01-01T00:00:00'"), std::string::npos);
    for (const auto& [type, count] :
         std::vector<std::pair<std::string, std::size_t>>{{"IFCPROJECT", 1},
                                                          {"IFCSITE", 1},
                                                          {"IFCBUILDING", 1},
                                                          {"IFCBUILDINGSTOREY", 1},
                                                          {"IFCWALL", 4},
                                                          {"IFCSPACE", 1},
                                                          {"IFCDOOR", 1},
                                                          {"IFCWINDOW", 1},
                                                          {"IFCOPENINGELEMENT", 2},
                                                          {"IFCRELVOIDSELEMENT", 2},
                                                          {"IFCRELFILLSELEMENT", 2},
                                                          {"IFCRELCONTAINEDINSPATIALSTRUCTURE", 1},
                                                          {"IFCRELASSOCIATESMATERIAL", 1},
                                                          {"IFCOWNERHISTORY", 1},
                                                          {"IFCUNITASSIGNMENT", 1}}) {
        EXPECT_EQ(step.of(type).size(), count) << type;
    }
    const auto q = quantities(step);
    std::map<std::string, double> lengths;
    for (int id : step.of("IFCWALL")) {
        const Instance& w = step.instances.at(id);
        ASSERT_TRUE(q.count(id));
        lengths[unquote(w.args[7])] = q.at(id).at("Length");
        EXPECT_NEAR(q.at(id).at("Width"), 0.2, 1e-12);
        EXPECT_NEAR(q.at(id).at("Height"), 2.6, 1e-12);
        EXPECT_EQ(w.args[8], ".STANDARD.");
    }
    EXPECT_NEAR(lengths["w1"], 4.2, 1e-12);
    EXPECT_NEAR(lengths["w2"], 3.4, 1e-12);
    // The door's wall has its opening area taken off its net side area.
    for (int id : step.of("IFCWALL")) {
        if (unquote(step.instances.at(id).args[7]) != "w1") continue;
        EXPECT_NEAR(q.at(id).at("NetSideArea"), 4.2 * 2.6 - 0.9 * 2.1, 1e-9);
    }
    const int space = step.of("IFCSPACE")[0];
    EXPECT_EQ(unquote(step.instances.at(space).args[2]), "Living room");
    EXPECT_NEAR(q.at(space).at("NetFloorArea"), 4.0 * 3.2, 1e-9);
    EXPECT_NEAR(q.at(space).at("NetPerimeter"), 2 * (4.0 + 3.2), 1e-9);
    EXPECT_NEAR(q.at(space).at("Height"), 2.6, 1e-12);
    const Instance& door = step.instances.at(step.of("IFCDOOR")[0]);
    EXPECT_NEAR(std::stod(door.args[8]), 2.1, 1e-12);  // OverallHeight
    EXPECT_NEAR(std::stod(door.args[9]), 0.9, 1e-12);  // OverallWidth
    const Instance& window = step.instances.at(step.of("IFCWINDOW")[0]);
    EXPECT_NEAR(std::stod(window.args[8]), 1.2, 1e-12);
    EXPECT_NEAR(std::stod(window.args[9]), 1.4, 1e-12);
    // Each void relates a wall and an opening, each fill an opening and a door or window.
    for (int id : step.of("IFCRELVOIDSELEMENT")) {
        EXPECT_EQ(step.at(step.instances.at(id).args[4]).type, "IFCWALL");
        EXPECT_EQ(step.at(step.instances.at(id).args[5]).type, "IFCOPENINGELEMENT");
    }
    for (int id : step.of("IFCRELFILLSELEMENT")) {
        EXPECT_EQ(step.at(step.instances.at(id).args[4]).type, "IFCOPENINGELEMENT");
        const std::string filler = step.at(step.instances.at(id).args[5]).type;
        EXPECT_TRUE(filler == "IFCDOOR" || filler == "IFCWINDOW") << filler;
    }
}

TEST(Ifc, GlobalIdsAreValidUniqueAndDeterministic) {
    const model::FloorPlan plan = test_plans::apartment(25, false);
    const std::string a = write(plan, "a.ifc"), b = write(plan, "b.ifc");
    EXPECT_EQ(a.substr(a.find("DATA;")), b.substr(b.find("DATA;")));  // the name differs only
    static const std::regex guid(R"(^#\d+=IFC\w+\('([^']*)',#)");
    std::set<std::string> seen;
    std::size_t count = 0;
    std::istringstream lines(a);
    for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (!std::regex_search(line, m, guid)) continue;
        ++count;
        EXPECT_TRUE(std::regex_match(m[1].str(), std::regex("[0-3][0-9A-Za-z_$]{21}"))) << m[1];
        EXPECT_TRUE(seen.insert(m[1]).second) << "duplicate " << m[1];
    }
    EXPECT_GT(count, 30u);
    // Another scan's plan gets other GlobalIds.
    model::FloorPlan other = plan;
    other.input["path"] = "another-scan.ply";
    const std::string c = write(other, "c.ifc");
    const std::string project = "IFCPROJECT('";
    EXPECT_NE(a.substr(a.find(project), 40), c.substr(c.find(project), 40));
}

TEST(Ifc, GuidEncodingCarriesAVersion8Uuid) {
    const std::string g = step::ifc_guid("floorscan");
    ASSERT_EQ(g.size(), 22u);
    const std::string digits = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
    unsigned __int128 v = 0;
    for (char c : g) v = (v << 6) | static_cast<unsigned>(digits.find(c));
    const auto hi = static_cast<std::uint64_t>(v >> 64), lo = static_cast<std::uint64_t>(v);
    EXPECT_EQ((hi >> 12) & 0xF, 8u);  // version
    EXPECT_EQ(lo >> 62, 2u);          // variant 10
    EXPECT_EQ(step::ifc_guid("floorscan"), g);
    EXPECT_NE(step::ifc_guid("floorscan2"), g);
    step::Guids guids("seed");
    EXPECT_NE(guids("same"), guids("same"));  // asked twice, two distinct GlobalIds
}

TEST(Ifc, TwoLevelsAreTwoStoreysAtTheirElevations) {
    model::FloorPlan plan = test_plans::rectangular_room();
    model::Level upper = plan.levels[0];
    upper.name = "First floor";
    upper.floor_z = 2.9;
    upper.ceiling_z = 5.5;
    plan.levels.push_back(upper);  // the same ids on both levels
    const Step step = parse(write(plan, "two.ifc"));
    const auto storeys = step.of("IFCBUILDINGSTOREY");
    ASSERT_EQ(storeys.size(), 2u);
    EXPECT_EQ(unquote(step.instances.at(storeys[1]).args[2]), "First floor");
    EXPECT_NEAR(std::stod(step.instances.at(storeys[1]).args[9]), 2.9, 1e-12);
    EXPECT_EQ(step.of("IFCWALL").size(), 8u);
    EXPECT_EQ(step.of("IFCSPACE").size(), 2u);
    EXPECT_EQ(step.of("IFCRELCONTAINEDINSPATIALSTRUCTURE").size(), 2u);
}

TEST(Ifc, AssumedThicknessAndMaterialLayerSets) {
    const Step step = parse(write(test_plans::apartment(0, false), "apartment.ifc"));
    std::set<std::string> thicknesses;
    for (int id : step.of("IFCMATERIALLAYER")) thicknesses.insert(step.instances.at(id).args[1]);
    EXPECT_EQ(thicknesses, (std::set<std::string>{"0.1", "0.2"}));
    std::size_t assumed = 0;
    for (int id : step.of("IFCWALL")) {
        assumed += step.instances.at(id).args[3].find("not measured") != std::string::npos;
    }
    EXPECT_GT(assumed, 0u);
    for (int id : step.of("IFCMATERIALLAYERSETUSAGE")) {
        const Instance& u = step.instances.at(id);
        const double t =
            std::stod(step.at(split_args(step.at(u.args[0]).args[0].substr(1))[0]).args[1]);
        EXPECT_NEAR(std::stod(u.args[3]), -t / 2, 1e-12);  // the layer centred on the axis
    }
}

TEST(Ifc, TextsAreEncodedAndTheTimestampIsOptional) {
    model::FloorPlan plan = test_plans::rectangular_room();
    plan.levels[0].rooms[0].name =
        "K\xC3\xBC"
        "che 'A' \\ \xE2\x82\xAC";
    IfcOptions options;
    options.timestamp = "2024-05-01T10:00:00";
    const std::string text = write(plan, "names.ifc", options);
    EXPECT_NE(text.find("'K\\X2\\00FC\\X0\\che ''A'' \\\\ \\X2\\20AC\\X0\\'"), std::string::npos);
    EXPECT_NE(text.find("'2024-05-01T10:00:00'"), std::string::npos);
    EXPECT_NE(text.find(",1714557600);"), std::string::npos);  // IfcOwnerHistory.CreationDate
    for (char c : text) EXPECT_LT(static_cast<unsigned char>(c), 0x80u);
    options.timestamp = "yesterday";
    EXPECT_THROW(write(plan, "bad.ifc", options), UsageError);
    options = IfcOptions();
    options.default_wall_thickness_m = 0;
    EXPECT_THROW(write(plan, "bad.ifc", options), UsageError);
}

TEST(Ifc, NonFiniteGeometryIsLeftOutAndAnEmptyPlanIsValid) {
    model::FloorPlan plan = test_plans::rectangular_room();
    plan.levels[0].walls[1].end = {NAN, 1};
    plan.levels[0].rooms[0].polygon[2] = {INFINITY, 0};
    plan.levels[0].openings[0].center = {NAN, 0};
    const Step step = parse(write(plan, "nan.ifc"));
    EXPECT_EQ(step.of("IFCWALL").size(), 3u);
    EXPECT_EQ(step.of("IFCSPACE").size(), 0u);
    EXPECT_EQ(step.of("IFCDOOR").size(), 0u);
    EXPECT_EQ(step.of("IFCWINDOW").size(), 1u);
    const std::string text = write(plan, "non-finite.ifc");
    const std::string data = text.substr(text.find("DATA;"));
    EXPECT_EQ(data.find("nan"), std::string::npos);
    EXPECT_EQ(data.find("inf"), std::string::npos);
    const Step empty = parse(write(model::FloorPlan{}, "empty.ifc"));
    EXPECT_EQ(empty.of("IFCPROJECT").size(), 1u);
    EXPECT_EQ(empty.of("IFCBUILDINGSTOREY").size(), 0u);
}

TEST(Ifc, RealsAlwaysHaveADecimalPoint) {
    EXPECT_EQ(step::real(2), "2.");
    EXPECT_EQ(step::real(0.15), "0.15");
    EXPECT_EQ(step::real(-0.0), "0.");
    EXPECT_EQ(step::real(1e-5), "1.E-05");
    EXPECT_EQ(step::real(1.5e20), "1.5E+20");
    EXPECT_EQ(step::real(NAN), "0.");
}

}  // namespace
}  // namespace floorscan::exporter
