#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "floorscan/export/dxf.h"
#include "support/sample_plans.h"
#include "support/test_support.h"

// Opens plan.dxf in a real CAD program: LibreCAD's dxf2pdf (Debian package librecad, installed by
// scripts/setup-deps.sh --test). LibreCAD draws text with its own stroke fonts, so the PDF holds
// paths, not text; the checks read its content stream instead: enough line segments, every layer's
// colour, and more strokes when the labels are in.
namespace floorscan::exporter {
namespace {

using testing::read_text;
using testing::temp_dir;

bool have_librecad() { return std::system("command -v librecad > /dev/null 2>&1") == 0; }

// The decompressed content of every FlateDecode stream of a PDF, joined.
std::string pdf_content(const std::string& pdf) {
    std::string out;
    std::size_t pos = 0;
    while ((pos = pdf.find("stream", pos)) != std::string::npos) {
        std::size_t start = pos + 6;
        if (pdf.compare(start, 2, "\r\n") == 0) {
            start += 2;
        } else if (pdf[start] == '\n') {
            start += 1;
        } else {
            pos = start;
            continue;
        }
        std::size_t end = pdf.find("endstream", start);
        if (end == std::string::npos) break;
        z_stream z{};
        inflateInit(&z);
        z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(pdf.data() + start));
        z.avail_in = static_cast<uInt>(end - start);
        char buf[1 << 16];
        int rc = Z_OK;
        while (rc == Z_OK) {
            z.next_out = reinterpret_cast<Bytef*>(buf);
            z.avail_out = sizeof buf;
            rc = inflate(&z, Z_NO_FLUSH);
            out.append(buf, sizeof buf - z.avail_out);
        }
        inflateEnd(&z);
        pos = end + 9;
    }
    return out;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
}

// Converts dir/plan.dxf to dir/plan.pdf. dxf2pdf's -o takes no value in LibreCAD 2.2, so the
// output folder (-t) names the result.
std::string convert(const std::string& dir) {
    std::string cmd = "cd '" + dir + "' && QT_QPA_PLATFORM=offscreen XDG_RUNTIME_DIR='" + dir +
                      "' timeout 120 librecad dxf2pdf -a -t '" + dir + "' plan.dxf > '" + dir +
                      "/librecad.log' 2>&1";
    int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << read_text(dir + "/librecad.log");
    return read_text(dir + "/plan.pdf");
}

TEST(LibreCad, ConvertsPlanDxfToPdf) {
    if (!have_librecad()) {
        GTEST_SKIP() << "librecad is not installed (scripts/setup-deps.sh --test): skipping the "
                        "DXF-in-a-real-CAD-program test";
    }
    std::string dir = temp_dir("full");
    write_dxf(test_plans::apartment(30, false), dir + "/plan.dxf");
    std::string pdf = convert(dir);
    ASSERT_GT(pdf.size(), 2000u);
    EXPECT_EQ(pdf.compare(0, 5, "%PDF-"), 0);
    std::string content = pdf_content(pdf);
    EXPECT_GT(count(content, " l\n"), 500u) << "too few line segments: DXF not drawn";
    // Layer colours (ACI 30 orange DOORS, 4 cyan WINDOWS, 5 blue DIMENSIONS, 8 grey ROOMS) reach
    // the page, so LibreCAD read the LAYER table and put the entities on their layers.
    EXPECT_NE(content.find("1 0.498039215 0 SCN"), std::string::npos);
    EXPECT_NE(content.find("0 1 1 SCN"), std::string::npos);
    EXPECT_NE(content.find("0 0 1 SCN"), std::string::npos);
    EXPECT_TRUE(std::regex_search(content, std::regex("0\\.50\\d* 0\\.50\\d* 0\\.50\\d* SCN")));

    std::string bare_dir = temp_dir("bare");
    DxfOptions bare;
    bare.dimensions = false;
    bare.room_labels = false;
    write_dxf(test_plans::apartment(30, false), bare_dir + "/plan.dxf", bare);
    std::string bare_content = pdf_content(convert(bare_dir));
    // LibreCAD strokes its text, so the labels and dimension values add many segments.
    EXPECT_GT(count(content, " l\n"), count(bare_content, " l\n") + 500);

    // The DIMENSION entities alone: LibreCAD rebuilds them (lines, ticks, values) from their
    // definition points.
    std::string dims_dir = temp_dir("dims");
    DxfOptions dims = bare;
    dims.dimensions = true;
    write_dxf(test_plans::apartment(30, false), dims_dir + "/plan.dxf", dims);
    ASSERT_NE(read_text(dims_dir + "/plan.dxf").find("DIMENSION"), std::string::npos);
    std::string dims_content = pdf_content(convert(dims_dir));
    EXPECT_GT(count(dims_content, " l\n"), count(bare_content, " l\n") + 200);
}

}  // namespace
}  // namespace floorscan::exporter
