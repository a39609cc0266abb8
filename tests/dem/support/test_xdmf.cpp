// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_xdmf.hpp"

#include "h5/file.hpp"
#include "test_support.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <sstream>

namespace tomodem::test {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The element tree as JSON (comments dropped): tag, attrib, text, children.
const char* to_json = R"(
import sys, json, xml.etree.ElementTree as E
def j(e):
    return {"tag": e.tag, "attrib": e.attrib, "text": (e.text or "").strip(),
            "children": [j(c) for c in e]}
print(json.dumps(j(E.parse(sys.argv[1]).getroot())))
)";

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string x; in >> x;)
        w.push_back(x);
    return w;
}

std::string attr(const json& e, const std::string& name, const std::string& otherwise = "") {
    return e.at("attrib").contains(name) ? e.at("attrib").at(name).get<std::string>() : otherwise;
}

std::vector<const json*> children(const json& e, const std::string& tag) {
    std::vector<const json*> c;
    for (const auto& x : e.at("children"))
        if (x.at("tag") == tag)
            c.push_back(&x);
    return c;
}

class Checker {
public:
    Checker(fs::path dir, XdmfCheck& out) : dir_(std::move(dir)), out_(out) {}

    void grid(const json& g) {
        const std::string name = attr(g, "Name");
        if (attr(g, "GridType", "Uniform") == "Collection") {
            auto& members = out_.collections[name];
            for (const auto* c : children(g, "Grid")) {
                members.push_back(attr(*c, "Name"));
                grid(*c);
            }
            return;
        }
        XdmfGrid r;
        r.name = name;
        const auto topology = children(g, "Topology");
        if (topology.size() != 1 || attr(*topology[0], "TopologyType") != "Polyvertex" ||
            attr(*topology[0], "NodesPerElement") != "1")
            return problem(name + ": expected one Polyvertex topology of one node per element");
        r.points = std::stoull(attr(*topology[0], "NumberOfElements", "0"));
        const auto geometry = children(g, "Geometry");
        if (geometry.size() != 1 || attr(*geometry[0], "GeometryType") != "XYZ" ||
            children(*geometry[0], "DataItem").size() != 1)
            return problem(name + ": expected one XYZ geometry of one DataItem");
        const std::vector<std::size_t> xyz = {r.points, 3};
        if (item(*children(*geometry[0], "DataItem")[0], name + " geometry") != xyz)
            problem(name + ": the geometry is not [points][3]");
        if (const auto time = children(g, "Time"); !time.empty()) {
            r.has_time = true;
            r.time = std::strtod(attr(*time[0], "Value").c_str(), nullptr);
        }
        for (const auto* a : children(g, "Attribute")) {
            const std::string where = name + " attribute " + attr(*a, "Name");
            r.attributes.push_back(attr(*a, "Name"));
            const auto items = children(*a, "DataItem");
            if (items.size() != 1 || attr(*a, "Center") != "Node") {
                problem(where + ": expected one node-centred DataItem");
                continue;
            }
            const auto dims = item(*items[0], where);
            const std::string type = attr(*a, "AttributeType", "Scalar");
            const bool shape_ok =
                !dims.empty() && dims[0] == r.points &&
                ((type == "Scalar" && (dims.size() == 1 || (dims.size() == 2 && dims[1] == 1))) ||
                 (type == "Vector" && dims.size() == 2 && dims[1] == 3) ||
                 (type == "Matrix" && dims.size() == 2));
            if (!shape_ok)
                problem(fmt::format("{}: a {} of [{}] on {} points", where, type,
                                    fmt::join(dims, "]["), r.points));
        }
        out_.grids.push_back(r);
    }

private:
    void problem(const std::string& p) { out_.problems.push_back(p); }

    // A DataItem's dimensions, after checking it against what it names.
    std::vector<std::size_t> item(const json& e, const std::string& where) {
        std::vector<std::size_t> dims;
        for (const auto& w : words(attr(e, "Dimensions")))
            dims.push_back(std::stoull(w));
        std::size_t count = 1;
        for (auto d : dims)
            count *= d;
        if (dims.empty())
            problem(where + ": a DataItem without Dimensions");
        if (attr(e, "ItemType") == "HyperSlab") {
            const auto parts = children(e, "DataItem");
            if (parts.size() != 2)
                return problem(where + ": a hyperslab needs a selection and a source"), dims;
            const auto selection = item(*parts[0], where + " selection");
            const auto source = item(*parts[1], where + " source");
            const auto values = words(parts[0]->at("text"));
            if (selection.size() != 2 || selection[0] != 3 || selection[1] != source.size() ||
                values.size() != 3 * source.size())
                return problem(where + ": the selection is not start, stride, count per axis"),
                       dims;
            std::vector<std::size_t> selected;
            for (std::size_t k = 0; k < source.size(); ++k) {
                const auto start = std::stoull(values[k]);
                const auto stride = std::stoull(values[source.size() + k]);
                const auto n = std::stoull(values[2 * source.size() + k]);
                if (n == 0 || start + (n - 1) * stride >= source[k])
                    problem(fmt::format("{}: axis {} selects past the source's {}", where, k,
                                        source[k]));
                selected.push_back(n);
            }
            if (selected != dims)
                problem(fmt::format("{}: Dimensions [{}] but the selection counts [{}]", where,
                                    fmt::join(dims, " "), fmt::join(selected, " ")));
            return dims;
        }
        const std::string format = attr(e, "Format", "XML");
        const std::string text = e.at("text");
        if (format == "XML") {
            if (words(text).size() != count)
                problem(fmt::format("{}: {} values for Dimensions [{}]", where, words(text).size(),
                                    fmt::join(dims, " ")));
            return dims;
        }
        if (format != "HDF")
            return problem(where + ": Format " + format), dims;
        const auto colon = text.find(':');
        if (colon == std::string::npos)
            return problem(where + ": '" + text + "' is not FILE:/DATASET"), dims;
        const std::string dataset = text.substr(colon + 1);
        try {
            const fs::path file = dir_ / text.substr(0, colon);
            auto it = files_.find(file.string());
            if (it == files_.end())
                it = files_.emplace(file.string(), h5::File::open_read(file)).first;
            const auto& f = it->second;
            if (!f.exists(dataset))
                return problem(where + ": no dataset " + text), dims;
            if (f.shape(dataset) != dims)
                problem(fmt::format("{}: {} is [{}], declared [{}]", where, dataset,
                                    fmt::join(f.shape(dataset), " "), fmt::join(dims, " ")));
            // XDMF's defaults: Float, 4 bytes (1 for the chars).
            const std::string number = attr(e, "NumberType", "Float");
            const std::string kind = number == "Float"                     ? "float"
                                     : number == "Int" || number == "Char" ? "int"
                                                                           : "uint";
            const std::size_t bytes = std::stoull(
                attr(e, "Precision", number == "Char" || number == "UChar" ? "1" : "4"));
            const auto stored = f.element_type(dataset);
            if (stored.kind != kind || stored.bytes != bytes)
                problem(fmt::format("{}: {} holds {} of {} bytes, declared {} {}", where, dataset,
                                    stored.kind, stored.bytes, number, bytes));
        } catch (const std::exception& x) {
            problem(where + ": " + x.what());
        }
        return dims;
    }

    fs::path dir_;
    XdmfCheck& out_;
    std::map<std::string, h5::File> files_;
};

} // namespace

XdmfCheck check_xdmf(const fs::path& xmf) {
    XdmfCheck out;
    const auto r =
        run_shell("python3 -c " + shell_quote(to_json) + " " + shell_quote(xmf.string()) + " 2>&1");
    if (r.exit_code != 0) {
        out.problems.push_back("not well-formed XML: " + r.out);
        return out;
    }
    const auto root = json::parse(r.out);
    if (root.at("tag") != "Xdmf" || children(root, "Domain").size() != 1)
        out.problems.push_back("expected <Xdmf> holding one <Domain>");
    Checker check(xmf.parent_path(), out);
    for (const auto* d : children(root, "Domain"))
        for (const auto* g : children(*d, "Grid"))
            check.grid(*g);

    const std::string text = read_file(xmf);
    const std::string open = "<!-- provenance: ";
    const auto at = text.find(open);
    const auto end = text.find(" -->", at);
    if (at == std::string::npos || end == std::string::npos)
        out.problems.push_back("no provenance comment");
    else
        out.provenance_json = text.substr(at + open.size(), end - at - open.size());
    return out;
}

} // namespace tomodem::test
