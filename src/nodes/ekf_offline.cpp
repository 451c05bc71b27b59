// ekf_offline: ekf_node (and navsat_transform_node) on a bag, without a master (see offline_runner.h).
//
//   ekf_offline --config ekf.yaml [--config more.yaml] [--param name=value ...]
//               [--namespace /ns] [--clock-hz 100] [--summary counts.json] --output filtered.bag input.bag
//   ekf_offline --pipeline nodes.yaml [--clock-hz 100] [--summary counts.json] --output filtered.bag input.bag
//
// Parameters are read as the nodes read them from their private namespace (the
// YAML files as `rosparam load` would put them there; later files and --param
// override earlier ones); an invalid one stops it with the same message. A
// pipeline file lists nodes as a launch file would:
//
//   nodes:
//     - {name: ekf_map, type: ekf, namespace: /chair, config: [ekf_map_chair.yaml],
//        params: {publish_tf: false}, remap: {odometry/filtered: odometry/filtered_map}}
//     - {name: navsat_transform, type: navsat, config: [navsat_transform.yaml], remap: {gps/fix: /fix}}
//
// (config paths relative to the pipeline file's directory).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <rosbag/exceptions.h>

#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/navsat_parameters.h"
#include "wheelchair_localization/ros/offline_runner.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/yaml_parameters.h"

namespace wl = wheelchair_localization::ros_interface;

namespace
{

int usage(const std::string& problem)
{
  std::cerr << "ekf_offline: " << problem << "\n"
            << "usage: ekf_offline --config ekf.yaml [--config more.yaml] [--param name=value ...]\n"
            << "                   [--namespace /ns] [--clock-hz HZ] --output filtered.bag input.bag\n"
            << "       ekf_offline --pipeline nodes.yaml [--clock-hz HZ] --output filtered.bag input.bag\n";
  return 2;
}

void merge(wl::TreeParameterSource& into, const wl::TreeParameterSource& from)
{
  for (const std::string& name : from.names())
  {
    XmlRpc::XmlRpcValue value;
    from.fetch(name, value);
    into.set(name, value);
  }
}

// What each filter counted, as JSON (for scripts: the benchmarks count the compass flags from it).
void writeSummaryJson(const wl::OfflineRunner& runner, const std::string& path)
{
  std::ofstream out(path);
  out << "{\"filters\": [";
  bool first_filter = true;
  for (const auto& filter : runner.filters())
  {
    out << (first_filter ? "" : ", ") << "{\"name\": \"" << filter.first.name << "\", \"namespace\": \""
        << filter.first.node_namespace << "\", \"sensors\": {";
    first_filter = false;
    const auto& counters = filter.second->scheduler().sensorCounters();
    const auto& sensors = filter.second->parameters().sensors;
    for (std::size_t i = 0; i < sensors.size() && i < counters.size(); ++i)
    {
      const auto& c = counters[i];
      out << (i ? ", " : "") << "\"" << sensors[i].name << "\": {\"received\": " << c.received
          << ", \"fused\": " << c.fused << ", \"corrected_late\": " << c.corrected_late
          << ", \"rejected_by_gate\": " << c.rejected_by_gate << ", \"dropped_by_model\": " << c.dropped_by_model
          << ", \"nis_sum\": " << c.nis_sum << ", \"nis_rows\": " << c.nis_rows << "}";
    }
    out << "}";
    if (const wheelchair_localization::chair::ChairModel* chair = filter.second->chairModel())
    {
      const auto status = chair->status(ros::Time::now().toSec());
      out << ", \"chair\": {\"compass_disturbances\": " << status.compass_disturbances
          << ", \"yaw_samples_skipped\": " << status.yaw_samples_skipped
          << ", \"zero_velocity_updates\": " << status.zero_velocity_updates
          << ", \"still_gyro_samples_averaged\": " << status.still_gyro_samples_averaged
          << ", \"still_gyro_noise_std_radps\": " << status.still_gyro_noise_std_radps
          << ", \"gps_fixes_gated\": " << status.gps_fixes_gated
          << ", \"gps_fixes_held_as_jumps\": " << status.gps_fixes_held_as_jumps
          << ", \"gyro_bias_z_radps\": " << status.gyro_bias_radps[2]
          << ", \"gyro_bias_z_std_radps\": " << status.gyro_bias_std_radps[2]
          << ", \"odometry_scale\": " << status.odometry_scale
          << ", \"odometry_scale_std\": " << status.odometry_scale_std << ", \"gps_bias_m\": [" << status.gps_bias_m[0]
          << ", " << status.gps_bias_m[1] << "]"
          << ", \"compass_offset_rad\": " << status.compass_offset_rad
          << ", \"compass_offset_std_rad\": " << status.compass_offset_std_rad
          << ", \"ground_speeds_fused\": " << status.ground_speeds_fused
          << ", \"doppler_std_mps\": " << status.doppler_std_mps
          << ", \"gps_bias_process_std_m\": " << status.gps_bias_process_std_m
          << ", \"magnetic_field_samples\": " << status.magnetic_field_samples
          << ", \"magnetic_field_disturbances\": " << status.magnetic_field_disturbances << "}";
    }
    out << "}";
  }
  out << "]}\n";
}

void printSummary(const wl::OfflineRunner& runner, const wl::OfflineSummary& summary)
{
  std::cout << "ekf_offline: " << summary.messages_read << " messages read, " << summary.messages_delivered
            << " delivered to nodes, " << summary.cycles << " cycles, " << summary.outputs_written
            << " outputs written";
  if (summary.messages_of_wrong_type > 0)
  {
    std::cout << ", " << summary.messages_of_wrong_type << " of the wrong type (not fused)";
  }
  std::cout << "\n";
  for (const auto& filter : runner.filters())
  {
    const auto& counters = filter.second->scheduler().sensorCounters();
    const auto& sensors = filter.second->parameters().sensors;
    for (std::size_t i = 0; i < sensors.size() && i < counters.size(); ++i)
    {
      const auto& c = counters[i];
      std::cout << "  " << filter.first.name << " " << sensors[i].name << " ("
                << wl::OfflineRunner::resolve(filter.first, sensors[i].topic) << "): " << c.received
                << " measurements, " << c.fused << " fused, " << c.corrected_late << " corrected late, "
                << c.rejected_by_gate << " rejected by the gate, " << c.rejected_invalid << " invalid, "
                << c.rejected_out_of_order << " out of order, " << c.dropped_by_model
                << " dropped by the wheelchair model\n";
    }
    if (const wheelchair_localization::chair::ChairModel* chair = filter.second->chairModel())
    {
      const auto status = chair->status(ros::Time::now().toSec());
      std::cout << "  " << filter.first.name << " wheelchair model: " << status.compass_disturbances
                << " compass disturbances flagged, " << status.yaw_samples_skipped << " compass samples skipped, "
                << status.zero_velocity_updates << " zero-velocity updates, " << status.gps_fixes_gated
                << " GPS fixes gated, " << status.gps_fixes_held_as_jumps << " held as multipath jumps; gyro bias z "
                << status.gyro_bias_radps[2] << " +- " << status.gyro_bias_std_radps[2] << " rad/s, odometry scale "
                << status.odometry_scale << " +- " << status.odometry_scale_std << ", GPS bias " << status.gps_bias_m[0]
                << ", " << status.gps_bias_m[1] << " m\n";
    }
  }
}

wl::TreeParameterSource loadSources(const std::vector<std::string>& configs, const std::vector<std::string>& overrides)
{
  wl::TreeParameterSource source;
  for (const std::string& path : configs)
  {
    merge(source, wl::TreeParameterSource(wl::loadYamlParameterFile(path)));
  }
  for (const std::string& assignment : overrides)
  {
    const std::string::size_type equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0)
    {
      throw wl::YamlParameterError("--param takes name=value, got '" + assignment + "'");
    }
    source.set(assignment.substr(0, equals), wl::yamlScalar(assignment.substr(equals + 1), false));
  }
  return source;
}

void addFilter(wl::OfflineRunner& runner, const wl::OfflineNodeSetup& setup, const wl::TreeParameterSource& source)
{
  std::vector<std::string> ignored;
  const wl::EkfNodeParameters parameters = wl::loadEkfNodeParameters(source, ignored);
  for (const std::string& message : ignored)
  {
    std::cerr << "ekf_offline: " << setup.name << ": " << message << "\n";
  }
  runner.addFilter(setup, parameters);
}

std::string text(XmlRpc::XmlRpcValue& value, const std::string& what)
{
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString)
  {
    throw wl::YamlParameterError(what + " must be a string");
  }
  return static_cast<std::string>(value);
}

// The nodes of a pipeline file, added to the runner in its order.
void loadPipeline(const std::string& path, wl::OfflineRunner& runner)
{
  XmlRpc::XmlRpcValue pipeline = wl::loadYamlParameterFile(path);
  if (!pipeline.hasMember("nodes") || pipeline["nodes"].getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    throw wl::YamlParameterError(path + ": a pipeline needs a list 'nodes'");
  }
  const std::string directory = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  XmlRpc::XmlRpcValue& nodes = pipeline["nodes"];
  for (int i = 0; i < nodes.size(); ++i)
  {
    XmlRpc::XmlRpcValue& node = nodes[i];
    const std::string where = path + ": nodes[" + std::to_string(i) + "]";
    if (node.getType() != XmlRpc::XmlRpcValue::TypeStruct || !node.hasMember("type"))
    {
      throw wl::YamlParameterError(where + " needs a type (ekf or navsat)");
    }
    wl::OfflineNodeSetup setup;
    setup.name = node.hasMember("name") ? text(node["name"], where + ".name") : "node" + std::to_string(i);
    if (node.hasMember("namespace"))
    {
      setup.node_namespace = text(node["namespace"], where + ".namespace");
    }
    if (node.hasMember("remap"))
    {
      if (node["remap"].getType() != XmlRpc::XmlRpcValue::TypeStruct)
      {
        throw wl::YamlParameterError(where + ".remap must map names to names");
      }
      for (auto& remap : node["remap"])
      {
        setup.remappings[remap.first] = text(remap.second, where + ".remap." + remap.first);
      }
    }
    std::vector<std::string> configs;
    if (node.hasMember("config"))
    {
      XmlRpc::XmlRpcValue& list = node["config"];
      if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
      {
        throw wl::YamlParameterError(where + ".config must be a list of files");
      }
      for (int j = 0; j < list.size(); ++j)
      {
        const std::string file = text(list[j], where + ".config");
        configs.push_back(!file.empty() && file[0] == '/' ? file : directory + "/" + file);
      }
    }
    wl::TreeParameterSource source = loadSources(configs, {});
    if (node.hasMember("params"))
    {
      merge(source, wl::TreeParameterSource(node["params"]));
    }
    const std::string type = text(node["type"], where + ".type");
    if (type == "ekf")
    {
      addFilter(runner, setup, source);
    }
    else if (type == "navsat")
    {
      runner.addNavSat(setup, wl::loadNavSatParameters(source));
    }
    else
    {
      throw wl::YamlParameterError(where + ".type is '" + type + "', must be ekf or navsat");
    }
  }
}

}  // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
  std::string pipeline;
  std::string output;
  std::string input;
  std::string summary_path;
  wl::OfflineOptions options;
  wl::OfflineNodeSetup single;
  single.name = "ekf_node";
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    const bool has_value = i + 1 < argc;
    if (argument == "--config" && has_value)
    {
      configs.push_back(argv[++i]);
    }
    else if (argument == "--param" && has_value)
    {
      overrides.push_back(argv[++i]);
    }
    else if (argument == "--pipeline" && has_value)
    {
      pipeline = argv[++i];
    }
    else if (argument == "--summary" && has_value)
    {
      summary_path = argv[++i];
    }
    else if (argument == "--output" && has_value)
    {
      output = argv[++i];
    }
    else if (argument == "--namespace" && has_value)
    {
      single.node_namespace = argv[++i];
    }
    else if (argument == "--clock-hz" && has_value)
    {
      char* end = nullptr;
      options.clock_hz = std::strtod(argv[++i], &end);
      if (end == nullptr || *end != '\0' || !(options.clock_hz > 0.0 && options.clock_hz <= 1e6))
      {
        return usage("--clock-hz must be a number in (0, 1e6]");
      }
    }
    else if (argument == "-h" || argument == "--help")
    {
      usage("runs ekf_node's filter on a bag without a master");
      return 0;
    }
    else if (!argument.empty() && argument[0] != '-' && input.empty())
    {
      input = argument;
    }
    else
    {
      return usage("unexpected argument '" + argument + "'");
    }
  }
  if (input.empty() || output.empty())
  {
    return usage("an input bag and --output are required");
  }
  if (pipeline.empty() == configs.empty())
  {
    return usage("either --config files or one --pipeline");
  }
  ros::Time::init();
  wl::OfflineRunner runner(options);
  try
  {
    if (pipeline.empty())
    {
      addFilter(runner, single, loadSources(configs, overrides));
    }
    else
    {
      loadPipeline(pipeline, runner);
    }
  }
  catch (const wl::YamlParameterError& error)
  {
    std::cerr << "ekf_offline: " << error.what() << "\n";
    return 2;
  }
  catch (const wl::ParameterError& error)
  {
    std::cerr << "ekf_offline: " << error.what() << "\n";
    return 2;
  }
  try
  {
    printSummary(runner, runner.run(input, output));
    if (!summary_path.empty())
    {
      writeSummaryJson(runner, summary_path);
    }
  }
  catch (const std::runtime_error& error)  // rosbag::BagException (reading) is one, as is BagWriter's
  {
    std::cerr << "ekf_offline: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
