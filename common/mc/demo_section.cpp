#include "mc/demo_section.h"

#include "mc/text_file.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace mc {

using nlohmann::json;

bool writeDemoSection(const std::string& dir, const DemoSection& section, std::string* error) {
    json j;
    j["heading"] = section.heading;
    j["intro"] = section.intro;
    j["tables"] = json::array();
    for (const DemoTable& t : section.tables)
        j["tables"].push_back({{"title", t.title}, {"text", t.text}});
    j["figures"] = json::array();
    for (const DemoFigure& f : section.figures) {
        json figure = {{"file", f.file}, {"title", f.title}, {"caption", f.caption}};
        if (!f.series.empty()) {
            figure["series"] = json::array();
            for (const DemoFrame& frame : f.series)
                figure["series"].push_back({{"file", frame.file}, {"label", frame.label}});
        }
        j["figures"].push_back(figure);
    }
    return writeTextFileAtomically(dir + "/section.json", j.dump(2) + "\n", error);
}

bool readDemoSection(const std::string& dir, DemoSection& section, std::string* error) {
    const std::string path = dir + "/section.json";
    std::ifstream in(path);
    if (!in) {
        if (error) *error = path + ": missing (the lab's driver writes it; did it run?)";
        return false;
    }
    try {
        json j = json::parse(in);
        section = DemoSection{};
        section.heading = j.at("heading").get<std::string>();
        section.intro = j.value("intro", "");
        for (const json& t : j.value("tables", json::array()))
            section.tables.push_back(
                {t.at("title").get<std::string>(), t.at("text").get<std::string>()});
        for (const json& f : j.value("figures", json::array())) {
            DemoFigure figure{f.at("file").get<std::string>(), f.value("title", ""),
                              f.value("caption", "")};
            for (const json& frame : f.value("series", json::array()))
                figure.series.push_back(
                    {frame.at("file").get<std::string>(), frame.value("label", "")});
            section.figures.push_back(figure);
        }
    } catch (const json::exception& e) {
        if (error) *error = path + ": " + e.what();
        return false;
    }
    return true;
}

} // namespace mc
