#include "coordinator/evolution/vision_list.h"

#include <algorithm>
#include <functional>

#include "proto/assert.h"

namespace mg::coordinator {

std::string_view vision_neuron_name(VisionNeuron v) {
  switch (v) {
    case VisionNeuron::kSva: return "sva";
    case VisionNeuron::kSvd: return "svd";
    case VisionNeuron::kSvaz: return "svaz";
  }
  return "?";
}

std::string_view vision_neuron_word(VisionNeuron v) {
  switch (v) {
    case VisionNeuron::kSva: return "alpha";
    case VisionNeuron::kSvd: return "signed distance";
    case VisionNeuron::kSvaz: return "beta";
  }
  return "?";
}

proto::NeuronKind vision_neuron_kind(VisionNeuron v) {
  switch (v) {
    case VisionNeuron::kSva: return proto::NeuronKind::kVisionAlpha;
    case VisionNeuron::kSvd: return proto::NeuronKind::kVisionSignedDistance;
    case VisionNeuron::kSvaz: return proto::NeuronKind::kVisionBeta;
  }
  return proto::NeuronKind::kVisionAlpha;
}

std::optional<VisionNeuron> vision_neuron_from_name(std::string_view name) {
  for (VisionNeuron v : kVisionNeurons) {
    if (vision_neuron_name(v) == name) return v;
  }
  return std::nullopt;
}

bool has_vision_neuron(const VisionList& list, VisionNeuron v) {
  return std::find(list.begin(), list.end(), v) != list.end();
}

bool is_canonical(const VisionList& list) {
  return std::adjacent_find(list.begin(), list.end(), std::greater_equal<VisionNeuron>()) == list.end();
}

Status add_vision_neuron(VisionList& list, VisionNeuron v) {
  if (has_vision_neuron(list, v)) {
    return Status::invalid_argument("'" + std::string(vision_neuron_name(v)) + "' given twice");
  }
  list.insert(std::upper_bound(list.begin(), list.end(), v), v);
  return Status::ok();
}

Result<VisionList> parse_vision_list(std::string_view text) {
  VisionList list;
  if (text.empty() || text == "none") return list;
  std::size_t start = 0;
  for (int item = 0; start <= text.size(); ++item) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view name = text.substr(start, comma - start);
    const std::string where = "vision[" + std::to_string(item) + "]";
    const std::optional<VisionNeuron> v = vision_neuron_from_name(name);
    if (!v) {
      return Status::invalid_argument(where + ": unknown vision neuron '" + std::string(name) +
                                      "' (expected sva, svd or svaz)");
    }
    MG_RETURN_IF_ERROR(add_vision_neuron(list, *v).with_context(where));
    start = comma + 1;
  }
  return list;
}

std::string format_vision_list(const VisionList& list) {
  MG_ASSERT(is_canonical(list), "format_vision_list: the list is not canonical");
  std::string s;
  for (VisionNeuron v : list) {
    if (!s.empty()) s += ",";
    s += vision_neuron_name(v);
  }
  return s;
}

}  // namespace mg::coordinator
