// The flight log's on-disk format (docs/flight_log.md): a file header, then records
//
//   [type u8][payload length u32 LE][payload][CRC-32 LE of type + length + payload]
//
// Numbers are little-endian, doubles IEEE 754 bit patterns, so a log decodes to exactly the
// values that were recorded. Inputs are what the FlightStack read from hal (and the few inputs
// given to the tracker directly); decisions are what it did; side records carry what a report
// needs but the flight software never saw (the simulator's world and truth).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "hal/autopilot_link.hpp"
#include "hal/target_cameras.hpp"
#include "map/map_frames.hpp"
#include "params/params.hpp"
#include "platform_linux/common/byte_codec.hpp"
#include "predict/prediction.hpp"
#include "tracker/tracker_types.hpp"

namespace kestrel::flightlog {

inline constexpr char kMagic[8] = {'K', 'E', 'S', 'T', 'L', 'O', 'G', '1'};
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kFileHeaderLength = 12;  // magic, version u16, reserved u16
inline constexpr std::size_t kRecordOverhead = 1 + 4 + 4;
inline constexpr std::uint32_t kMaxPayload = 8u << 20;  // 8 MiB: a full-resolution depth frame fits

enum class RecordType : std::uint8_t {
    kHeader = 1,  // board, capacities, parameters (always the first record)
    // inputs: what the flight stack read
    kClock = 10,               // i64 us: one Clock::now()
    kVehicleState = 11,        // AutopilotLink::poll_state
    kLinkHealth = 12,          // AutopilotLink::health
    kDetections = 13,          // TargetCameras::poll (the batch)
    kCameraExtrinsic = 14,     // TargetCameras::extrinsic
    kDepthFrame = 15,          // DepthCamera::poll (pixels the mapper reads, zero runs compressed)
    kDepthExtrinsic = 16,      // DepthCamera::extrinsic
    kExternalPrediction = 17,  // Tracker::set_external_prediction (ground-truth protocol)
    kTrackerCommand = 18,      // Tracker::command_*
    kPlannerFailure = 19,      // Tracker::inject_planner_failure (simulated faults): i64 until
    // decisions: what it did
    kCycle = 40,             // CycleStatus of one planning cycle (without stage times)
    kSetpoint = 41,          // AutopilotLink::send_setpoint (+ the status the link returned)
    kAutopilotCommand = 42,  // AutopilotLink::command (+ the status the link returned)
    // side records
    kSimWorld = 70,    // arena bounds and obstacles
    kSimSample = 71,   // TraceSample: truth at 10 Hz
    kSimSummary = 72,  // the simulator's scores at the end
    // markers
    kBudgetReached = 90,  // the byte budget was reached: nothing follows
    kEnd = 91,            // closed cleanly: u64 records written before it
};
const char* to_string(RecordType type);
bool is_input(RecordType type);
bool is_decision(RecordType type);
bool is_known(std::uint8_t type);

using tracker::TrackerCommand;  // recorded as its u8 value

// Which build a log belongs to: replay needs the same board and capacities.
struct BoardIdentity {
    std::string name;
    std::string capacities;             // "name=value;" of every capacity and task rate / budget
    std::uint64_t fingerprint() const;  // FNV-1a 64 of `capacities`
};
BoardIdentity this_board();

struct LogHeader {
    BoardIdentity board;
    std::string source;           // "kestrel_sim", "kestrel_flight", ...
    std::string params_text;      // every parameter as `name value`, exactly round-tripping
    bool has_depth = false;       // the flight stack had a depth camera
    std::int32_t pixel_skip = 1;  // depth pixels recorded: every pixel_skip-th row and column
};

// Exact text of all parameters (doubles with 17 significant digits).
std::string params_to_text(const Params& params);

using platform::ByteReader;
using platform::ByteWriter;

// --- payloads ------------------------------------------------------------------------------
void encode_header(ByteWriter& w, const LogHeader& h);
bool decode_header(ByteReader& r, LogHeader& h);
void encode_vehicle_state(ByteWriter& w, bool has, const hal::VehicleState& s);
bool decode_vehicle_state(ByteReader& r, bool& has, hal::VehicleState& s);
void encode_link_health(ByteWriter& w, const hal::LinkHealth& h);
bool decode_link_health(ByteReader& r, hal::LinkHealth& h);
void encode_detection(ByteWriter& w, const hal::TargetDetection& d);
hal::TargetDetection decode_detection(ByteReader& r);
void encode_prediction(ByteWriter& w, const predict::TargetPrediction& p, Timestamp now);
bool decode_prediction(ByteReader& r, predict::TargetPrediction& p, Timestamp& now);
void encode_cycle(ByteWriter& w, const tracker::CycleStatus& s);  // stage times left out
bool decode_cycle(ByteReader& r, tracker::CycleStatus& s);
void encode_setpoint(ByteWriter& w, const hal::Setpoint& s, Status returned);
bool decode_setpoint(ByteReader& r, hal::Setpoint& s, Status& returned);

}  // namespace kestrel::flightlog
