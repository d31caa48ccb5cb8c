// report.html opened in headless Chromium (Debian's chromium): no console errors, every image
// loads, the verdict table is there. Skipped with a message when chromium is not installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.h"

namespace floorscan::testing {
namespace {

std::string find_chromium() {
    for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
        if (std::filesystem::exists(p)) return p;
    }
    return "";
}

// Injected first into <head> of a copy of the page: it records errors (script errors, resource
// load failures, console.error), then on load re-fetches every <img> and SVG <image>, measures
// the inline SVGs and writes what it found as JSON into <pre id="floorscan-probe">.
const char* kProbe = R"(<script>
window.__errors = [];
window.addEventListener('error', function (e) {
  var t = e.target;
  if (t && t !== window) window.__errors.push('resource failed: ' + (t.tagName || t.nodeName));
  else window.__errors.push('error: ' + e.message);
}, true);
(function () {
  var original = console.error;
  console.error = function () {
    window.__errors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    original.apply(console, arguments);
  };
})();
window.addEventListener('load', function () {
  var images = [].slice.call(document.querySelectorAll('img, image'));
  var pending = images.length, loaded = 0, failed = [];
  function report() {
    var svgs = [].slice.call(document.querySelectorAll('svg'));
    var drawn = svgs.filter(function (s) { var r = s.getBoundingClientRect(); return r.width > 0 && r.height > 0; });
    var verdict = document.querySelector('table#verdict');
    var out = document.createElement('pre');
    out.id = 'floorscan-probe';
    out.textContent = JSON.stringify({errors: window.__errors, images: images.length,
      loaded: loaded, failed: failed, svgs: svgs.length, drawn: drawn.length,
      verdict_rows: verdict ? verdict.rows.length : 0});
    document.body.appendChild(out);
  }
  if (!pending) return report();
  images.forEach(function (el) {
    var src = el.tagName.toLowerCase() === 'img' ? el.src
        : (el.getAttribute('href') || el.getAttributeNS('http://www.w3.org/1999/xlink', 'href'));
    var probe = new Image();
    probe.onload = function () {
      if (probe.naturalWidth > 0) loaded++; else failed.push(String(src).slice(0, 40));
      if (--pending === 0) report();
    };
    probe.onerror = function () { failed.push(String(src).slice(0, 40)); if (--pending === 0) report(); };
    probe.src = src;
  });
});
</script>)";

std::string unescape(std::string s) {
    for (auto [from, to] : {std::pair<const char*, const char*>{"&lt;", "<"},
                            {"&gt;", ">"},
                            {"&quot;", "\""},
                            {"&amp;", "&"}}) {
        for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += std::strlen(to)) {
            s.replace(p, std::strlen(from), to);
        }
    }
    return s;
}

// Opens `html` in headless Chromium and returns the probe's findings (throws when there are none).
nlohmann::json check_in_chromium(const std::string& chromium, const std::string& html,
                                 std::string* log) {
    const std::string dir = temp_dir("chromium");
    std::string page = read_text(html);
    auto head = page.find("<head>");
    page.insert(head == std::string::npos ? 0 : head + 6, kProbe);
    write_text(dir + "/page.html", page);
    std::filesystem::create_directories(dir + "/profile");
    const std::string cmd = "timeout 120 '" + chromium +
                            "' --headless --no-sandbox --disable-gpu --disable-quic "
                            "--no-first-run --disable-background-networking "
                            "--disable-component-update --disable-sync --user-data-dir='" +
                            dir + "/profile' --virtual-time-budget=20000 --dump-dom 'file://" +
                            dir + "/page.html' > '" + dir + "/dom.html' 2> '" + dir + "/log.txt'";
    int rc = std::system(cmd.c_str());
    *log = read_text(dir + "/log.txt");
    const std::string dom = read_text(dir + "/dom.html");
    const std::string open = "<pre id=\"floorscan-probe\">";
    auto a = dom.find(open);
    auto b = a == std::string::npos ? a : dom.find("</pre>", a);
    if (b == std::string::npos) {
        throw std::runtime_error("chromium (exit " + std::to_string(rc) +
                                 ") left no probe result for " + html);
    }
    return nlohmann::json::parse(unescape(dom.substr(a + open.size(), b - a - open.size())));
}

void expect_clean(const nlohmann::json& p, const std::string& log, int min_images) {
    EXPECT_TRUE(p["errors"].empty()) << p.dump();
    EXPECT_TRUE(p["failed"].empty()) << p.dump();
    EXPECT_GE(p["images"].get<int>(), min_images) << p.dump();
    EXPECT_EQ(p["loaded"], p["images"]) << p.dump();
    EXPECT_EQ(p["drawn"], p["svgs"]) << p.dump();
    EXPECT_GE(p["verdict_rows"].get<int>(), 8) << p.dump();  // header, 7 tests, the verdict
    EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
}

TEST(SensorReportBrowser, ReportsOpenCleanlyInChromium) {
    const std::string chromium = find_chromium();
    if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: skipping the browser check";
    std::string dir = temp_dir("report");
    auto sim = run_floorscan(
        "-q sensor simulate --model kinect_v1 --distances 800:2400:400 --frames 20 --width 64 "
        "--height 48 --flying 0.005 -o '" +
        dir + "/rec'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    for (const char* method : {"default", "dissertation"}) {
        SCOPED_TRACE(method);
        const std::string out = dir + "/" + method;
        auto an = run_floorscan("-q sensor analyze '" + dir + "/rec' --method " + method + " -o '" +
                                out + "'");
        ASSERT_EQ(an.exit_code, 0) << an.output;
        std::string log;
        nlohmann::json p = check_in_chromium(chromium, out + "/report.html", &log);
        std::printf("%s report in chromium: %s\n", method, p.dump().c_str());
        // 5 distances: heat maps of 4 shown, 3 each, and their colour bars: 24 images.
        expect_clean(p, log, 24);
        EXPECT_GE(p["svgs"].get<int>(), 5 + 12);
    }
}

// The check has teeth: a page with a broken image, a script error and no verdict table fails.
TEST(SensorReportBrowser, TheCheckCatchesABrokenPage) {
    const std::string chromium = find_chromium();
    if (chromium.empty()) GTEST_SKIP() << "chromium is not installed: skipping the browser check";
    std::string dir = temp_dir("broken");
    write_text(dir + "/bad.html",
               "<!DOCTYPE html><html><head><title>x</title></head><body>"
               "<svg width=\"10\" height=\"10\"><image href=\"data:image/png;base64,AAAA\" "
               "width=\"10\" height=\"10\"/></svg><img src=\"missing.png\">"
               "<script>console.error('boom'); undefinedFunction();</script></body></html>");
    std::string log;
    nlohmann::json p = check_in_chromium(chromium, dir + "/bad.html", &log);
    EXPECT_EQ(p["images"], 2);
    EXPECT_EQ(p["loaded"], 0);
    EXPECT_EQ(p["failed"].size(), 2u);
    EXPECT_EQ(p["verdict_rows"], 0);
    std::string errors = p["errors"].dump();
    EXPECT_NE(errors.find("console.error: boom"), std::string::npos) << errors;
    EXPECT_NE(errors.find("undefinedFunction"), std::string::npos) << errors;
    EXPECT_NE(errors.find("resource failed: IMG"), std::string::npos) << errors;
}

}  // namespace
}  // namespace floorscan::testing
