// io-private: a YamlOut over an emitter that an io writer owns (for the blocks that the layers
// above add to its document).
#pragma once

#include <fivebar/io/yaml_out.hpp>

namespace fivebar::io {

struct YamlOutAccess {
  static YamlOut wrap(YAML::Emitter& e);
};

}  // namespace fivebar::io
