#include "floorscan/io/e57_xml.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <pugixml.hpp>

#include "floorscan/core/error.h"

namespace floorscan::io::e57 {

namespace {

// Reports a problem at a node of the XML: its offset in the text mapped back to the file.
class XmlContext {
public:
    XmlContext(const PagedFile& file, std::uint64_t xml_physical)
        : file_(file), xml_logical_(physical_to_logical(xml_physical)) {}

    [[noreturn]] void fail_at(std::ptrdiff_t text_offset, const std::string& detail) const {
        std::uint64_t off = text_offset < 0 ? 0 : static_cast<std::uint64_t>(text_offset);
        file_.fail(logical_to_physical(xml_logical_ + off), "E57 XML section: " + detail);
    }
    [[noreturn]] void fail(const pugi::xml_node& node, const std::string& detail) const {
        fail_at(node.offset_debug(), "<" + std::string(node.name()) + ">: " + detail);
    }

    std::int64_t integer(const pugi::xml_node& node, const char* text, const char* what) const {
        errno = 0;
        char* end = nullptr;
        long long v = std::strtoll(text, &end, 10);
        while (end && (*end == ' ' || *end == '\n' || *end == '\r' || *end == '\t')) ++end;
        if (errno != 0 || end == text || (end && *end != '\0'))
            fail(node, std::string("invalid integer ") + what + " \"" + text + "\"");
        return v;
    }
    std::uint64_t count(const pugi::xml_node& node, const char* text, const char* what) const {
        std::int64_t v = integer(node, text, what);
        if (v < 0) fail(node, std::string("negative ") + what + " " + text);
        return static_cast<std::uint64_t>(v);
    }
    double real(const pugi::xml_node& node, const char* text, const char* what) const {
        errno = 0;
        char* end = nullptr;
        double v = std::strtod(text, &end);
        while (end && (*end == ' ' || *end == '\n' || *end == '\r' || *end == '\t')) ++end;
        if (end == text || (end && *end != '\0') || !std::isfinite(v))
            fail(node, std::string("invalid number ") + what + " \"" + text + "\"");
        return v;
    }
    // The value of a numeric element (Float, Integer or ScaledInteger); empty means 0.
    double value(const pugi::xml_node& node) const {
        const char* text = node.child_value();
        while (*text == ' ' || *text == '\n' || *text == '\r' || *text == '\t') ++text;
        if (*text == '\0') return 0.0;
        std::string type = node.attribute("type").value();
        if (type == "Integer") return static_cast<double>(integer(node, text, "value"));
        double v = real(node, text, "value");
        if (type == "ScaledInteger") {
            v = v * node.attribute("scale").as_double(1.0) + node.attribute("offset").as_double();
        }
        return v;
    }

private:
    const PagedFile& file_;
    std::uint64_t xml_logical_;
};

Field parse_field(const XmlContext& ctx, const pugi::xml_node& node) {
    Field f;
    f.name = node.name();
    const std::string type = node.attribute("type").value();
    if (type == "Float") {
        f.kind = FieldKind::kFloat;
        std::string precision = node.attribute("precision").value();
        if (!precision.empty() && precision != "single" && precision != "double")
            ctx.fail(node, "unknown Float precision \"" + precision + "\"");
        f.single = precision == "single";
        f.bits = f.single ? 32 : 64;
        auto lo = node.attribute("minimum"), hi = node.attribute("maximum");
        if (lo && hi) {
            f.has_float_limits = true;
            f.float_minimum = ctx.real(node, lo.value(), "minimum");
            f.float_maximum = ctx.real(node, hi.value(), "maximum");
        }
        return f;
    }
    if (type != "Integer" && type != "ScaledInteger") {
        ctx.fail(node, "prototype field of type \"" + type +
                           "\" is not supported (Integer, ScaledInteger or Float expected)");
    }
    f.kind = type == "Integer" ? FieldKind::kInteger : FieldKind::kScaledInteger;
    auto lo = node.attribute("minimum"), hi = node.attribute("maximum");
    f.minimum =
        lo ? ctx.integer(node, lo.value(), "minimum") : std::numeric_limits<std::int64_t>::min();
    f.maximum =
        hi ? ctx.integer(node, hi.value(), "maximum") : std::numeric_limits<std::int64_t>::max();
    if (f.minimum > f.maximum) {
        ctx.fail(node, "minimum " + std::to_string(f.minimum) + " exceeds maximum " +
                           std::to_string(f.maximum));
    }
    if (f.kind == FieldKind::kScaledInteger) {
        auto scale = node.attribute("scale"), offset = node.attribute("offset");
        f.scale = scale ? ctx.real(node, scale.value(), "scale") : 1.0;
        f.offset = offset ? ctx.real(node, offset.value(), "offset") : 0.0;
        if (f.scale == 0.0) ctx.fail(node, "scale is zero");
    }
    f.bits = bits_for_range(f.minimum, f.maximum);
    return f;
}

// The terminals of a prototype in depth-first order: one bytestream each (ASTM E2807, 9.3).
void collect_fields(const XmlContext& ctx, const pugi::xml_node& node, const std::string& prefix,
                    std::vector<Field>& out, int depth) {
    for (pugi::xml_node child : node.children()) {
        if (child.type() != pugi::node_element) continue;
        const std::string type = child.attribute("type").value();
        if (type == "Structure") {
            if (depth > 8) ctx.fail(child, "prototype nested too deeply");
            collect_fields(ctx, child, prefix + child.name() + ".", out, depth + 1);
            continue;
        }
        Field f = parse_field(ctx, child);
        f.name = prefix + f.name;
        out.push_back(std::move(f));
    }
}

void parse_pose(const XmlContext& ctx, const pugi::xml_node& pose, ScanHeader& scan) {
    if (!pose) return;
    scan.has_pose = true;
    if (auto r = pose.child("rotation")) {
        Eigen::Quaterniond q(ctx.value(r.child("w")), ctx.value(r.child("x")),
                             ctx.value(r.child("y")), ctx.value(r.child("z")));
        if (!(q.norm() > 1e-9)) ctx.fail(r, "pose rotation is not a unit quaternion");
        scan.rotation = q.normalized();
    }
    if (auto t = pose.child("translation")) {
        scan.translation = Eigen::Vector3d(ctx.value(t.child("x")), ctx.value(t.child("y")),
                                           ctx.value(t.child("z")));
    }
}

void parse_color_limits(const XmlContext& ctx, const pugi::xml_node& limits, ScanHeader& scan) {
    if (!limits) return;
    static constexpr const char* kMin[3] = {"colorRedMinimum", "colorGreenMinimum",
                                            "colorBlueMinimum"};
    static constexpr const char* kMax[3] = {"colorRedMaximum", "colorGreenMaximum",
                                            "colorBlueMaximum"};
    for (int c = 0; c < 3; ++c) {
        scan.color_minimum[c] = ctx.value(limits.child(kMin[c]));
        scan.color_maximum[c] = ctx.value(limits.child(kMax[c]));
        if (!(scan.color_maximum[c] > scan.color_minimum[c])) return;
    }
    scan.has_color_limits = true;
}

ScanHeader parse_scan(const XmlContext& ctx, const pugi::xml_node& node, std::size_t index) {
    ScanHeader scan;
    scan.name = node.child_value("name");
    scan.guid = node.child_value("guid");
    if (scan.name.empty()) scan.name = "scan " + std::to_string(index);
    pugi::xml_node points = node.child("points");
    if (!points) ctx.fail(node, "scan " + std::to_string(index) + " has no <points>");
    if (std::string(points.attribute("type").value()) != "CompressedVector")
        ctx.fail(points, "points is not a CompressedVector");
    auto offset = points.attribute("fileOffset"), records = points.attribute("recordCount");
    if (!offset || !records) ctx.fail(points, "fileOffset or recordCount missing");
    scan.section_physical = ctx.count(points, offset.value(), "fileOffset");
    scan.records = ctx.count(points, records.value(), "recordCount");
    pugi::xml_node prototype = points.child("prototype");
    if (!prototype) ctx.fail(points, "no prototype");
    collect_fields(ctx, prototype, "", scan.fields, 0);
    for (pugi::xml_node codec : points.child("codecs").children()) {
        if (codec.type() != pugi::node_element) continue;
        if (codec.child("bitPackCodec") || std::strcmp(codec.name(), "bitPackCodec") == 0) continue;
        ctx.fail(codec, "only the bit-pack codec is supported");
    }
    parse_pose(ctx, node.child("pose"), scan);
    parse_color_limits(ctx, node.child("colorLimits"), scan);
    const bool cartesian = scan.find("cartesianX") >= 0 && scan.find("cartesianY") >= 0 &&
                           scan.find("cartesianZ") >= 0;
    const bool spherical = scan.find("sphericalRange") >= 0 && scan.find("sphericalAzimuth") >= 0 &&
                           scan.find("sphericalElevation") >= 0;
    if (!cartesian && !spherical) {
        ctx.fail(prototype, "scan \"" + scan.name +
                                "\" has neither cartesianX/Y/Z nor sphericalRange/Azimuth/"
                                "Elevation");
    }
    return scan;
}

}  // namespace

int ScanHeader::find(const std::string& field_name) const {
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].name == field_name) return static_cast<int>(i);
    }
    return -1;
}

unsigned bits_for_range(std::int64_t minimum, std::int64_t maximum) {
    std::uint64_t range = static_cast<std::uint64_t>(maximum) - static_cast<std::uint64_t>(minimum);
    return range == 0 ? 0u : 64u - static_cast<unsigned>(__builtin_clzll(range));
}

XmlSection parse_xml(const std::string& xml, const PagedFile& file, std::uint64_t xml_physical) {
    XmlContext ctx(file, xml_physical);
    pugi::xml_document doc;
    pugi::xml_parse_result parsed =
        doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed) ctx.fail_at(parsed.offset, std::string("malformed XML: ") + parsed.description());
    pugi::xml_node root = doc.child("e57Root");
    if (!root) ctx.fail_at(0, "no <e57Root> element");
    XmlSection section;
    section.guid = root.child_value("guid");
    section.library_version = root.child_value("e57LibraryVersion");
    std::size_t index = 0;
    for (pugi::xml_node child : root.child("data3D").children()) {
        if (child.type() != pugi::node_element) continue;
        section.scans.push_back(parse_scan(ctx, child, index++));
    }
    return section;
}

}  // namespace floorscan::io::e57
