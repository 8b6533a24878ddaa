// Between the routing library's plain structs and saviour_msgs: RadioFrame (with a flooded
// LinkReport as its payload), LinkReport and RouteTable; and the node's own row of the
// simulator's SignalMatrix as measured links.
#ifndef SAVIOUR_ROUTING_NODE_CONVERSION_H_
#define SAVIOUR_ROUTING_NODE_CONVERSION_H_

#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/status.h"
#include "saviour/routing/frame.h"
#include "saviour/routing/link_state.h"

namespace saviour::routing {

saviour_msgs::msg::RadioFrame ToMessage(const Frame& frame);
// Fails on a frame that does not make sense (unknown class, unparsable link state).
Result<Frame> FromMessage(const saviour_msgs::msg::RadioFrame& message);

saviour_msgs::msg::LinkReport ToLinkReport(const LinkState& state);
LinkState FromLinkReport(const saviour_msgs::msg::LinkReport& report);
saviour_msgs::msg::RouteTable ToRouteTable(const std::string& self, int64_t stamp_ns,
                                           const RoutingTable& table);

// The links `self` measures: its row of the matrix, neighbours with a delivery ratio above 0.
// Fails if `self` is not in the matrix or the matrix is malformed (sizes, NaN).
Result<std::vector<LinkMeasurement>> OwnLinks(const saviour_msgs::msg::SignalMatrix& matrix,
                                              const std::string& self);

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_NODE_CONVERSION_H_
