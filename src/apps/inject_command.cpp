/** @brief `ins_ndt_fdie inject`: a copy of a bag with sensor faults (see bag_fault_injection.h). */
#include "command_line.h"

#include <bag_fault_injection.h>

#include <iostream>
#include <sstream>

namespace ins_ndt_fdie::apps {
namespace {

std::string injectUsage() {
  std::ostringstream s;
  s << "usage: ins_ndt_fdie inject --in B.bag --out B2.bag --fault KIND[:key=value,...] [...]\n"
       "  keys: topic (default per kind), start [s after the first message, 5],\n"
       "        duration [s, per kind], magnitude (per kind); several --fault compose\n"
       "  kinds:\n";
  for (const auto& [kind, description] : faultKinds())
    s << "    " << kind << ": " << description << "\n";
  return s.str();
}

}  // namespace

int injectCommand(const std::vector<std::string>& args) {
  const std::string usage = injectUsage();
  return runSubcommand("inject", usage, args, [&args, &usage]() {
    CommandLine cl("inject", usage);
    cl.option("in", true).option("out", true).option("fault", true, true);
    cl.parse(args);
    std::vector<BagFault> faults;
    for (const std::string& spec : cl.getAll("fault")) {
      try {
        faults.push_back(parseBagFault(spec));
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
    }
    const InjectionReport r = injectBagFaults(cl.get("in"), cl.get("out"), faults);
    std::cout << "inject: " << r.messages_read << " messages read, " << r.messages_written
              << " written (" << r.messages_changed << " changed or added, " << r.messages_dropped
              << " dropped)";
    if (r.bytes_cut) std::cout << ", " << r.bytes_cut << " bytes cut";
    std::cout << " -> " << cl.get("out") << "\n";
    return 0;
  });
}

}  // namespace ins_ndt_fdie::apps
