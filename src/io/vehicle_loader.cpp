#include "balsim/io/vehicle_loader.hpp"

#include <algorithm>
#include <filesystem>

#include "balsim/legacy/deck.hpp"
#include "balsim/io/vehicle_yaml.hpp"

namespace balsim {

bool is_deck_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".dat" || ext == ".deck" || ext == ".inp";
}

Vehicle load_vehicle(const std::string& path) {
  if (is_deck_path(path)) return deck_to_vehicle(read_deck(path));
  return load_vehicle_yaml(path);
}

}  // namespace balsim
