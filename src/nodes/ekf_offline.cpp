// ekf_offline: ekf_node on a bag, without a master (see offline_runner.h).
//
//   ekf_offline --config ekf.yaml [--config more.yaml] [--param name=value ...]
//               [--namespace /ns] [--clock-hz 100] --output filtered.bag input.bag
//
// Parameters are read as ekf_node reads them from its private namespace (the
// YAML files as `rosparam load` would put them there; later files and --param
// override earlier ones); an invalid one stops it with the same message.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <rosbag/exceptions.h>

#include "wheelchair_localization/ros/ekf_parameters.h"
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
            << "                   [--namespace /ns] [--clock-hz HZ] --output filtered.bag input.bag\n";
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

void printSummary(const wl::OfflineRunner& runner, const wl::OfflineSummary& summary)
{
  std::cout << "ekf_offline: " << summary.messages_read << " messages read, " << summary.messages_to_sensors
            << " to sensors, " << summary.cycles << " cycles, " << summary.odometry_written
            << " odometry messages written";
  if (summary.messages_of_wrong_type > 0)
  {
    std::cout << ", " << summary.messages_of_wrong_type << " of the wrong type (not fused)";
  }
  std::cout << "\n";
  const auto& counters = runner.engine().scheduler().sensorCounters();
  const auto& sensors = runner.engine().parameters().sensors;
  for (std::size_t i = 0; i < sensors.size() && i < counters.size(); ++i)
  {
    const auto& c = counters[i];
    std::cout << "  " << sensors[i].name << " (" << sensors[i].topic << "): " << c.received << " measurements, "
              << c.fused << " fused, " << c.corrected_late << " corrected late, " << c.rejected_by_gate
              << " rejected by the gate, " << c.rejected_invalid << " invalid, " << c.rejected_out_of_order
              << " out of order, " << c.dropped_by_model << " dropped by the wheelchair model\n";
  }
}

}  // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
  std::string output;
  std::string input;
  wl::OfflineOptions options;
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
    else if (argument == "--output" && has_value)
    {
      output = argv[++i];
    }
    else if (argument == "--namespace" && has_value)
    {
      options.node_namespace = argv[++i];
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
  ros::Time::init();
  wl::TreeParameterSource parameters_source;
  wl::EkfNodeParameters parameters;
  try
  {
    for (const std::string& path : configs)
    {
      merge(parameters_source, wl::TreeParameterSource(wl::loadYamlParameterFile(path)));
    }
    for (const std::string& assignment : overrides)
    {
      const std::string::size_type equals = assignment.find('=');
      if (equals == std::string::npos || equals == 0)
      {
        return usage("--param takes name=value, got '" + assignment + "'");
      }
      parameters_source.set(assignment.substr(0, equals),
                            wl::yamlScalar(assignment.substr(equals + 1), false));
    }
    std::vector<std::string> ignored;
    parameters = wl::loadEkfNodeParameters(parameters_source, ignored);
    for (const std::string& message : ignored)
    {
      std::cerr << "ekf_offline: " << message << "\n";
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
    wl::OfflineRunner runner(parameters, options);
    const wl::OfflineSummary summary = runner.run(input, output);
    printSummary(runner, summary);
  }
  catch (const rosbag::BagException& error)
  {
    std::cerr << "ekf_offline: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
