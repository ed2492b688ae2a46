#include "vision/coco_names.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <utility>

#include "common/diagnostics.h"

namespace canyon::vision {

const std::vector<std::string>& cocoClassNames() {
  static const std::vector<std::string> names = {
      "person",        "bicycle",      "car",           "motorcycle",    "airplane",
      "bus",           "train",        "truck",         "boat",          "traffic light",
      "fire hydrant",  "stop sign",    "parking meter", "bench",         "bird",
      "cat",           "dog",          "horse",         "sheep",         "cow",
      "elephant",      "bear",         "zebra",         "giraffe",       "backpack",
      "umbrella",      "handbag",      "tie",           "suitcase",      "frisbee",
      "skis",          "snowboard",    "sports ball",   "kite",          "baseball bat",
      "baseball glove", "skateboard",  "surfboard",     "tennis racket", "bottle",
      "wine glass",    "cup",          "fork",          "knife",         "spoon",
      "bowl",          "banana",       "apple",         "sandwich",      "orange",
      "broccoli",      "carrot",       "hot dog",       "pizza",         "donut",
      "cake",          "chair",        "couch",         "potted plant",  "bed",
      "dining table",  "toilet",       "tv",            "laptop",        "mouse",
      "remote",        "keyboard",     "cell phone",    "microwave",     "oven",
      "toaster",       "sink",         "refrigerator",  "book",          "clock",
      "vase",          "scissors",     "teddy bear",    "hair drier",    "toothbrush"};
  return names;
}

const std::vector<std::string>& cityscapesClassNames() {
  static const std::vector<std::string> names = {
      "unlabeled", "road",  "sidewalk", "building", "wall",  "fence",      "pole",
      "traffic light", "traffic sign", "vegetation", "terrain", "sky", "person", "rider",
      "car",       "truck", "bus",      "train",    "motorcycle", "bicycle"};
  return names;
}

std::string canonicalClassName(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // Darknet's coco.names predates the COCO renames; both spellings must select the same class.
  static const std::pair<const char*, const char*> kAliases[] = {
      {"motorbike", "motorcycle"},      {"aeroplane", "airplane"},
      {"sofa", "couch"},                {"tvmonitor", "tv"},
      {"pottedplant", "potted plant"},  {"diningtable", "dining table"},
      {"trafficlight", "traffic light"}, {"trafficsign", "traffic sign"}};
  for (const auto& [from, to] : kAliases)
    if (s == from) return to;
  return s;
}

std::vector<std::string> readClassNames(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open class-name file");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) names.push_back(line);
  }
  if (names.empty()) throw InputError(file.string(), 0, "class-name file lists no class");
  return names;
}

std::vector<bool> classFlags(const std::vector<std::string>& class_names,
                             const std::vector<std::string>& wanted, const std::string& key) {
  std::vector<std::string> canonical;
  canonical.reserve(class_names.size());
  for (const auto& n : class_names) canonical.push_back(canonicalClassName(n));
  std::vector<bool> flags(class_names.size(), false);
  for (const auto& w : wanted) {
    const auto it = std::find(canonical.begin(), canonical.end(), canonicalClassName(w));
    if (it == canonical.end()) throw UsageError(key + ": '" + w + "' is not a class of the model");
    flags[static_cast<std::size_t>(it - canonical.begin())] = true;
  }
  return flags;
}

}  // namespace canyon::vision
