// Plans a field with the agri C API and fills each aircraft's mission into a std::vector of
// MAVLink mission items, as MAVSDK's MissionRaw::MissionItem holds them (seq, frame, command,
// current, autocontinue, param1-4, x/y as degrees * 1e7, z in metres), ready for
// MissionRaw::upload_mission. The items come from the QGC WPL 110 export (one line per item).
//
//   mission FIELD.geojson [OPTIONS_JSON]
//
// Prints each mission's item count and its first and last commands; the exit code is the API's.
//
// Build: c++ -std=c++17 -I crates/agri-capi/include examples/c/mission.cpp -L target/debug -lagri_capi
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agri.h"

namespace {

// The fields of MAVSDK's mission_raw::MissionItem (MAVLink MISSION_ITEM_INT).
struct MissionItem {
    uint32_t seq = 0;
    uint32_t frame = 0;
    uint32_t command = 0;
    uint32_t current = 0;
    uint32_t autocontinue = 0;
    float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
    int32_t x = 0;  // latitude, degrees * 1e7
    int32_t y = 0;  // longitude, degrees * 1e7
    float z = 0;    // altitude, m
    uint32_t mission_type = 0;  // MAV_MISSION_TYPE_MISSION
};

// Owns a string the library returned.
struct AgriFree {
    void operator()(char *s) const { agri_free(s); }
};
using AgriString = std::unique_ptr<char, AgriFree>;

// The items of one QGC WPL 110 file: "seq current frame command p1 p2 p3 p4 lat lon alt autocontinue".
std::vector<MissionItem> parse_wpl(const std::string &text) {
    std::vector<MissionItem> items;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);  // "QGC WPL 110"
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::istringstream f(line);
        MissionItem it;
        double p[4], lat, lon, alt;
        f >> it.seq >> it.current >> it.frame >> it.command >> p[0] >> p[1] >> p[2] >> p[3] >> lat >> lon >> alt >>
            it.autocontinue;
        if (!f) throw std::runtime_error("bad WPL line: " + line);
        it.param1 = float(p[0]), it.param2 = float(p[1]), it.param3 = float(p[2]), it.param4 = float(p[3]);
        it.x = int32_t(std::lround(lat * 1e7));
        it.y = int32_t(std::lround(lon * 1e7));
        it.z = float(alt);
        items.push_back(it);
    }
    return items;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FIELD.geojson [OPTIONS_JSON]\n", argv[0]);
        return 2;
    }
    std::ifstream file(argv[1], std::ios::binary);
    if (!file) {
        std::fprintf(stderr, "error: cannot read %s\n", argv[1]);
        return 2;
    }
    std::string field((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    const char *options = argc > 2 ? argv[2] : nullptr;

    char *plan_raw = nullptr, *error_raw = nullptr;
    int code = agri_plan(field.c_str(), options, &plan_raw, &error_raw);
    AgriString plan(plan_raw), error(error_raw);
    if (code != AGRI_OK) {
        std::fprintf(stderr, "error: %s\n", error ? error.get() : "(no message)");
        return code;
    }
    char **files = nullptr;
    size_t n_files = 0;
    code = agri_export(plan.get(), "wpl", nullptr, &files, &n_files, &error_raw);
    error.reset(error_raw);
    if (code != AGRI_OK) {
        std::fprintf(stderr, "error: %s\n", error.get());
        return code;
    }
    std::vector<std::vector<MissionItem>> missions;
    try {
        for (size_t i = 0; i < n_files; i++) missions.push_back(parse_wpl(files[i]));
    } catch (const std::exception &e) {
        agri_free_files(files, n_files);
        std::fprintf(stderr, "error: %s\n", e.what());
        return 70;
    }
    agri_free_files(files, n_files);
    for (size_t i = 0; i < missions.size(); i++) {
        const auto &m = missions[i];
        for (size_t k = 0; k < m.size(); k++) {
            if (m[k].seq != k) {
                std::fprintf(stderr, "error: mission %zu: item %zu has seq %u\n", i, k, m[k].seq);
                return 70;
            }
        }
        std::printf("mission %zu: %zu items, first command %u, last command %u\n", i, m.size(),
                    m.empty() ? 0u : m.front().command, m.empty() ? 0u : m.back().command);
    }
    return 0;
}
