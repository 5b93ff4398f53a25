// A small XML checker and SVG checks for the tests (see xml_check.hpp).
#include "xml_check.hpp"

#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "test_support.hpp"

namespace peel::testing {
namespace {

// Parses the attributes of one start tag body ("name a=\"1\" b=\"2\"").
XmlElement parse_tag(const std::string& body) {
    XmlElement e;
    std::size_t i = body.find_first_of(" \t\n");
    e.name = body.substr(0, i);
    while (i != std::string::npos && i < body.size()) {
        i = body.find_first_not_of(" \t\n", i);
        if (i == std::string::npos) break;
        const std::size_t eq = body.find('=', i);
        if (eq == std::string::npos || eq + 1 >= body.size() || body[eq + 1] != '"')
            throw std::runtime_error("XML: unquoted attribute in <" + e.name + ">");
        const std::size_t close = body.find('"', eq + 2);
        if (close == std::string::npos) throw std::runtime_error("XML: unterminated attribute");
        if (!e.attrs.emplace(body.substr(i, eq - i), body.substr(eq + 2, close - eq - 2)).second)
            throw std::runtime_error("XML: repeated attribute in <" + e.name + ">");
        i = close + 1;
    }
    return e;
}

}  // namespace

// Checks well-formedness of the (entity-free) XML our SVG writer produces.
XmlDoc parse_xml(const std::string& s) {
    XmlDoc doc;
    std::vector<std::string> open;
    std::size_t roots = 0, i = 0;
    while (i < s.size()) {
        const std::size_t lt = s.find('<', i);
        const std::string text = s.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
        if (text.find_first_of(">&") != std::string::npos) throw std::runtime_error("XML: stray > or &");
        if (open.empty() && text.find_first_not_of(" \n") != std::string::npos)
            throw std::runtime_error("XML: text outside the root");
        doc.texts += text;
        if (lt == std::string::npos) break;
        const std::size_t gt = s.find('>', lt);
        if (gt == std::string::npos) throw std::runtime_error("XML: unterminated tag");
        std::string body = s.substr(lt + 1, gt - lt - 1);
        i = gt + 1;
        if (body.front() == '?') continue;
        if (body.front() == '/') {
            if (open.empty() || open.back() != body.substr(1)) throw std::runtime_error("XML: mismatched </" + body);
            open.pop_back();
            continue;
        }
        const bool empty = body.back() == '/';
        if (empty) body.pop_back();
        if (open.empty()) ++roots;
        XmlElement e = parse_tag(body);
        ++doc.counts[e.name];
        if (!empty) open.push_back(e.name);
        doc.elements.push_back(std::move(e));
    }
    if (!open.empty() || roots != 1) throw std::runtime_error("XML: unbalanced or several roots");
    return doc;
}

// Every number in an attribute value (path data, point lists, lengths).
std::vector<double> numbers_in(const std::string& value) {
    std::vector<double> out;
    const char* p = value.c_str();
    while (*p) {
        if (std::isdigit(static_cast<unsigned char>(*p)) || *p == '-' || *p == '.') {
            char* end = nullptr;
            out.push_back(std::strtod(p, &end));
            p = end > p ? end : p + 1;
        } else {
            ++p;
        }
    }
    return out;
}

// Reads and checks an SVG file: well-formed, 1000 wide, all numbers finite and on the canvas.
XmlDoc check_svg(const std::string& path) {
    const std::string text = read_file(path);
    const XmlDoc doc = parse_xml(text);
    REQUIRE(doc.elements.front().name == "svg");
    CHECK(doc.elements.front().attrs.at("width") == "1000");
    const double height = std::strtod(doc.elements.front().attrs.at("height").c_str(), nullptr);
    CHECK(height > 100.0);
    CHECK(text.find("nan") == std::string::npos);
    CHECK(text.find("inf") == std::string::npos);
    std::string first_bad;  // the first attribute holding a non-finite or off-canvas number
    for (const XmlElement& e : doc.elements)
        for (const auto& [name, value] : e.attrs) {
            if (name != "points" && name != "d" && name != "x" && name != "y" && name != "viewBox") continue;
            for (double v : numbers_in(value))
                if (first_bad.empty() && !(std::isfinite(v) && v >= -10.0 && v <= 1010.0 + height))
                    first_bad = e.name + " " + name + "=" + value.substr(0, 80);
        }
    CHECK(first_bad.empty());
    if (std::system("command -v xmllint >/dev/null 2>&1") == 0)
        CHECK(std::system(("xmllint --noout --huge '" + path + "'").c_str()) == 0);
    return doc;
}

// The (x, y) pixel pairs of the first element named name.
std::vector<Point> pixel_points(const XmlDoc& doc, const std::string& name) {
    for (const XmlElement& e : doc.elements)
        if (e.name == name) {
            const std::vector<double> v = numbers_in(e.attrs.at("points"));
            std::vector<Point> out;
            for (std::size_t i = 0; i + 1 < v.size(); i += 2) out.push_back({v[i], v[i + 1]});
            return out;
        }
    FAIL("no <" << name << ">");
    return {};
}

}  // namespace peel::testing
