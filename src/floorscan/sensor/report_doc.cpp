#include "floorscan/sensor/report_doc.h"

#include <sstream>

namespace floorscan::sensor::doc {

namespace {
std::string md_cell(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '<') {
            out += "&lt;";
        } else if (c == '>') {
            out += "&gt;";
        } else if (c == '&') {
            out += "&amp;";
        } else if (c == '"') {
            out += "&quot;";
        } else {
            out += c;
        }
    }
    return out;
}

void md_table(std::ostringstream& out, const Table& t) {
    out << "|";
    for (const auto& h : t.head) out << " " << md_cell(h) << " |";
    out << "\n|";
    for (std::size_t i = 0; i < t.head.size(); ++i) out << "---|";
    out << "\n";
    for (const auto& row : t.rows) {
        out << "|";
        for (const auto& c : row) out << " " << md_cell(c) << " |";
        out << "\n";
    }
    out << "\n";
}

// PASS / FAIL / NA cells are coloured by class.
std::string cell_class(const std::string& c) {
    if (c.find("FAIL") != std::string::npos) return " class=\"fail\"";
    if (c.find("PASS") != std::string::npos) return " class=\"pass\"";
    if (c == "NA") return " class=\"na\"";
    return "";
}

void html_table(std::ostringstream& out, const Table& t) {
    out << "<table" << (t.id.empty() ? "" : " id=\"" + escape(t.id) + "\"") << ">\n<tr>";
    for (const auto& h : t.head) out << "<th>" << escape(h) << "</th>";
    out << "</tr>\n";
    for (const auto& row : t.rows) {
        out << "<tr>";
        for (const auto& c : row) out << "<td" << cell_class(c) << ">" << escape(c) << "</td>";
        out << "</tr>\n";
    }
    out << "</table>\n";
}

constexpr const char* kStyle =
    "body{font-family:DejaVu Sans,Arial,sans-serif;margin:2em;max-width:1400px}"
    "table{border-collapse:collapse;font-size:13px;margin:1em 0}td,th{border:1px solid #bbb;"
    "padding:3px 6px;text-align:right}td:first-child,th:first-child{text-align:left}"
    "#verdict td,#definitions "
    "td{text-align:left}th{background:#eee}td.pass{background:#dff0d8}td.fail{background:#f8d7da}"
    "td.na{color:#777}figure{display:inline-block;margin:8px}"
    "figcaption{font-size:13px;color:#444}.warn{color:#a40}";
}  // namespace

void Document::add(Block::Kind kind, const std::string& s) {
    Block b;
    b.kind = kind;
    b.text = s;
    blocks_.push_back(std::move(b));
}

void Document::list(const std::vector<std::string>& items, bool warnings) {
    if (items.empty()) return;
    Block b;
    b.kind = warnings ? Block::Kind::kWarnings : Block::Kind::kList;
    b.items = items;
    blocks_.push_back(std::move(b));
}

void Document::table(const Table& t) {
    Block b;
    b.kind = Block::Kind::kTable;
    b.table = t;
    blocks_.push_back(std::move(b));
}

void Document::figure(const std::string& caption, const std::string& svg, const std::string& png) {
    Block b;
    b.kind = Block::Kind::kFigure;
    b.text = caption;
    b.svg = svg;
    b.png = png;
    blocks_.push_back(std::move(b));
}

std::string Document::markdown() const {
    std::ostringstream out;
    for (const auto& b : blocks_) {
        switch (b.kind) {
            case Block::Kind::kTitle:
                out << "# " << b.text << "\n\n";
                break;
            case Block::Kind::kSection:
                out << "## " << b.text << "\n\n";
                break;
            case Block::Kind::kSubsection:
                out << "### " << b.text << "\n\n";
                break;
            case Block::Kind::kText:
                out << b.text << "\n\n";
                break;
            case Block::Kind::kList:
            case Block::Kind::kWarnings:
                for (const auto& i : b.items) {
                    out << "- " << (b.kind == Block::Kind::kWarnings ? "Warning: " : "") << i
                        << "\n";
                }
                out << "\n";
                break;
            case Block::Kind::kTable:
                md_table(out, b.table);
                break;
            case Block::Kind::kFigure:
                out << "![" << b.text << "](" << b.png << ")\n\n";
                break;
        }
    }
    return out.str();
}

std::string Document::html(const std::string& title) const {
    std::ostringstream out;
    out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
        << escape(title) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n";
    for (const auto& b : blocks_) {
        switch (b.kind) {
            case Block::Kind::kTitle:
                out << "<h1>" << escape(b.text) << "</h1>\n";
                break;
            case Block::Kind::kSection:
                out << "<h2>" << escape(b.text) << "</h2>\n";
                break;
            case Block::Kind::kSubsection:
                out << "<h3>" << escape(b.text) << "</h3>\n";
                break;
            case Block::Kind::kText:
                out << "<p>" << escape(b.text) << "</p>\n";
                break;
            case Block::Kind::kList:
            case Block::Kind::kWarnings:
                out << "<ul>\n";
                for (const auto& i : b.items) {
                    out << (b.kind == Block::Kind::kWarnings ? "<li class=\"warn\">Warning: "
                                                             : "<li>")
                        << escape(i) << "</li>\n";
                }
                out << "</ul>\n";
                break;
            case Block::Kind::kTable:
                html_table(out, b.table);
                break;
            case Block::Kind::kFigure:
                out << "<figure>" << b.svg << "<figcaption>" << escape(b.text)
                    << "</figcaption></figure>\n";
                break;
        }
    }
    out << "</body></html>\n";
    return out.str();
}

}  // namespace floorscan::sensor::doc
