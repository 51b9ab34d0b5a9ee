// A mission killed (SIGKILL) at any moment leaves its session on disk as it went
// (live_session.hpp): review reads every image taken before the kill, explore --out refuses to
// replace the unfinished session without --force, and explore --resume goes on with it to the
// end, every image taken before the kill kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::station;

/// The journal's image records (whole lines only).
std::vector<nlohmann::json> journal_images(const fs::path& journal) {
    std::vector<nlohmann::json> images;
    std::ifstream in(journal);
    std::string line;
    while (std::getline(in, line)) {
        if (in.eof()) break;  // a line without its newline: torn
        const nlohmann::json record = nlohmann::json::parse(line);
        if (record["kind"] == "image") images.push_back(record);
    }
    return images;
}

/// Runs `station explore ARGS --out SESSION` and kills it once the journal holds `images` images
/// and a further `delay_ms`; returns whether it was killed (not ended).
bool explore_and_kill(const fs::path& session, int images, int delay_ms,
                      std::vector<std::string> args = {"--max-scans", "20"}) {
    args.insert(args.begin(), "explore");
    args.push_back("--out");
    args.push_back(session.string());
    const fs::path journal = session.string() + ".partial/journal.jsonl";
    // A hang guard of 600 s (ASan: 4 images in minutes).
    return testing::spawn_and_kill_when(
        args, [&] { return fs::exists(journal) && static_cast<int>(journal_images(journal).size()) >= images; }, delay_ms);
}

TEST(StationJournal, AMissionKilledAtAnyMomentLeavesASessionThatReviewReads) {
    const fs::path dir = testing::temp_dir("journal_killed");
    std::mt19937 random(7);
    for (const int images : {1, 3, 4, 7}) {
        const int delay_ms = std::uniform_int_distribution<int>(0, 400)(random);
        SCOPED_TRACE("killed after " + std::to_string(images) + " images and " + std::to_string(delay_ms) + " ms");
        const fs::path session = dir / ("s" + std::to_string(images));
        ASSERT_TRUE(explore_and_kill(session, images, delay_ms));
        const fs::path partial = session.string() + ".partial";
        const std::vector<nlohmann::json> taken = journal_images(partial / "journal.jsonl");
        ASSERT_GE(static_cast<int>(taken.size()), images);
        for (const nlohmann::json& image : taken) {
            EXPECT_TRUE(fs::is_regular_file(partial / "images" / (image["name"].get<std::string>() + ".ply"))) << image.dump();
        }
        // review SESSION reads the unfinished session beside it, every image the journal names.
        const auto review = station("review " + session.string() + " --views top --size 160x120 --out " +
                                    (dir / ("pics" + std::to_string(images))).string());
        ASSERT_EQ(review.exit_code, 0) << review.output;
        EXPECT_NE(review.output.find("is unfinished"), std::string::npos) << review.output;
        const std::size_t listed = nlohmann::json::parse(std::ifstream(partial / "poses.json"))["scans"].size();
        EXPECT_GE(listed, taken.size());
        EXPECT_NE(review.output.find(std::to_string(listed) + " images"), std::string::npos) << review.output;
        // Nothing is replaced without --force: the unfinished session stays as it was.
        const auto size_before = fs::file_size(partial / "journal.jsonl");
        const auto again = station("explore --max-scans 2 --out " + session.string());
        EXPECT_EQ(again.exit_code, 2) << again.output;
        EXPECT_NE(again.output.find("holds an unfinished session"), std::string::npos) << again.output;
        EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
        EXPECT_EQ(fs::file_size(partial / "journal.jsonl"), size_before);
    }
}

nlohmann::json evaluate(const fs::path& session, const fs::path& world) {
    const auto run = station("evaluate " + session.string() + " --world " + world.string(), false);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return nlohmann::json::parse(run.output, nullptr, false);
}

std::string file_bytes(const fs::path& file) { return testing::read_file(file); }

/// How many kills the resume test makes: NBV_RESUME_KILLS, else 6 (CI's share of the 20 the
/// acceptance asks for: each kill and resume takes about 14 s on 2 cores).
int resume_kills() {
    const char* n = std::getenv("NBV_RESUME_KILLS");
    return n ? std::max(1, std::atoi(n)) : 6;
}

// One seeded mission (two rooms and a door, 10 images uninterrupted) killed at random moments
// after its first image (NBV_RESUME_KILLS=20 for the acceptance's 20), each resumed with
// explore --resume: every resumed session Finished, every image taken before the kill is in it
// unchanged, and its completeness is within 1% of the uninterrupted run's. Prints one line per
// kill (the figures of docs/PERFORMANCE.md).
TEST(StationJournal, KilledMissionsEachResumeToFinished) {
    const fs::path dir = testing::temp_dir("journal_resume");
    const fs::path world = testing::two_rooms_world_file();
    const std::vector<std::string> options = {"--world", world.string(), "--seed", "3"};
    const auto started = std::chrono::steady_clock::now();
    const fs::path whole = dir / "whole";
    std::string command = "explore --out " + whole.string();
    for (const std::string& o : options) command += " " + o;
    ASSERT_EQ(station(command).exit_code, 0);
    const int whole_ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                              std::chrono::steady_clock::now() - started).count());
    const double whole_completeness = evaluate(whole, world)["completeness"].get<double>();
    const nlohmann::json whole_summary = nlohmann::json::parse(std::ifstream(whole / "summary.json"));
    std::printf("uninterrupted: %d images, %.1f min of mission time, completeness %.4f, %d ms\n",
                whole_summary["scans"].get<int>(), whole_summary["mission_time_s"].get<double>() / 60.0,
                whole_completeness, whole_ms);
    std::mt19937 random(11);
    for (int kill = 0; kill < resume_kills(); ++kill) {
        const int delay_ms = std::uniform_int_distribution<int>(0, whole_ms * 3 / 4)(random);
        SCOPED_TRACE("kill " + std::to_string(kill) + ", " + std::to_string(delay_ms) + " ms after the first image");
        const fs::path session = dir / ("k" + std::to_string(kill));
        if (!explore_and_kill(session, 1, delay_ms, options)) continue;  // it ended before the kill
        const fs::path partial = session.string() + ".partial";
        std::vector<std::pair<std::string, std::string>> taken;  // name, bytes
        for (const nlohmann::json& image : journal_images(partial / "journal.jsonl")) {
            const std::string name = image["name"].get<std::string>();
            taken.emplace_back(name, file_bytes(partial / "images" / (name + ".ply")));
        }
        ASSERT_FALSE(taken.empty());
        const auto resumed = station("explore --resume " + session.string());
        ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
        EXPECT_FALSE(fs::exists(partial));
        const nlohmann::json summary = nlohmann::json::parse(std::ifstream(session / "summary.json"));
        EXPECT_TRUE(summary["finished"].get<bool>());
        for (const auto& [name, bytes] : taken) {
            ASSERT_TRUE(fs::exists(session / "images" / (name + ".ply"))) << name;
            EXPECT_TRUE(file_bytes(session / "images" / (name + ".ply")) == bytes) << name << " changed";
        }
        const double completeness = evaluate(session, world)["completeness"].get<double>();
        EXPECT_NEAR(completeness, whole_completeness, 0.01);
        std::printf("kill %2d at %5d ms: %zu images before, %d after resuming, %.1f min of mission time, completeness %.4f\n",
                    kill, delay_ms, taken.size(), summary["scans"].get<int>(), summary["mission_time_s"].get<double>() / 60.0,
                    completeness);
    }
}

// What --resume cannot go on with is named, with exit code 2: no unfinished session, a mission
// option given with it, a checkpoint that is not one, a begin record whose options are not.
TEST(StationJournal, ResumeRefusesWhatItCannotGoOnWith) {
    const fs::path dir = testing::temp_dir("journal_resume_bad");
    auto run = station("explore --resume " + (dir / "none").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("nothing to resume"), std::string::npos) << run.output;
    run = station("explore --resume " + (dir / "none").string() + " --seed 4");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("--seed cannot be given with it"), std::string::npos) << run.output;
    run = station("explore --resume " + (dir / "none").string() + " --out " + (dir / "other").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    const fs::path session = dir / "s";
    ASSERT_TRUE(explore_and_kill(session, 2, 0));
    std::ofstream(session.string() + ".partial/resume.json") << R"({"format": "nbv-session-checkpoint", "version": 1, "mission": {"images": 3}})";
    run = station("explore --resume " + session.string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("resume.json: not a mission checkpoint"), std::string::npos) << run.output;
    // Found by fuzz_checkpoint: a count that is a number beyond int (a double) was converted,
    // undefined behaviour; an index past the images reached the map. Both are named now.
    nlohmann::json checkpoint = {{"format", "nbv-session-checkpoint"}, {"version", 1},
                                 {"mission", nlohmann::json::parse(std::ifstream(fs::path(NBV_FUZZ_CORPUS_DIR) / "checkpoint" / "two_images.json"))},
                                 {"simulator", {{"true_pose", {4.6, 4.0, 0.0}}, {"counters", {{"clock_s", 0.0}, {"images", 2}, {"frames", 2}, {"motions", 0}}}, {"truth", nlohmann::json::array()}}}};
    checkpoint["mission"]["executed"] = -1.16415e10;
    std::ofstream(session.string() + ".partial/resume.json", std::ios::trunc) << checkpoint.dump();
    run = station("explore --resume " + session.string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("an integer from"), std::string::npos) << run.output;
    checkpoint["mission"]["executed"] = 3;
    checkpoint["mission"]["planner"]["ring_images"] = {0, 7};
    std::ofstream(session.string() + ".partial/resume.json", std::ios::trunc) << checkpoint.dump();
    run = station("explore --resume " + session.string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("the ring names image 7 of 2"), std::string::npos) << run.output;
    // The begin record's options are checked as the command line checks them.
    const fs::path journal = session.string() + ".partial/journal.jsonl";
    std::ifstream in(journal);
    std::string first, rest, line;
    std::getline(in, first);
    while (std::getline(in, line)) rest += line + "\n";
    in.close();
    nlohmann::json begin = nlohmann::json::parse(first);
    begin["options"]["ring_images"] = 40;
    std::ofstream(journal, std::ios::trunc) << begin.dump() << "\n" << rest;
    run = station("explore --resume " + session.string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("journal.jsonl: \"ring_images\" must be 2 to 12"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace nbv
