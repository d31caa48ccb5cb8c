#pragma once

// A small document model for the sensor reports: headings, paragraphs, lists, tables and
// figures, written once and rendered both as Markdown (report.md) and as self-contained HTML
// (report.html, figures inlined as SVG).

#include <string>
#include <vector>

namespace floorscan::sensor::doc {

struct Table {
    std::string id;  // HTML id ("verdict" for the summary table)
    std::vector<std::string> head;
    std::vector<std::vector<std::string>> rows;
};

struct Block {
    enum class Kind { kTitle, kSection, kSubsection, kText, kList, kWarnings, kTable, kFigure };
    Kind kind = Kind::kText;
    std::string text;  // heading, paragraph, figure caption
    std::vector<std::string> items;
    Table table;
    std::string svg, png;  // figure: inline SVG (HTML) and the PNG's path (Markdown)
};

class Document {
public:
    void title(const std::string& s) { add(Block::Kind::kTitle, s); }
    void section(const std::string& s) { add(Block::Kind::kSection, s); }
    void subsection(const std::string& s) { add(Block::Kind::kSubsection, s); }
    void text(const std::string& s) { add(Block::Kind::kText, s); }
    void list(const std::vector<std::string>& items, bool warnings = false);
    void table(const Table& t);
    void figure(const std::string& caption, const std::string& svg, const std::string& png);

    std::string markdown() const;
    std::string html(const std::string& title) const;

private:
    void add(Block::Kind kind, const std::string& s);
    std::vector<Block> blocks_;
};

}  // namespace floorscan::sensor::doc
