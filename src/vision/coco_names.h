#pragma once
// Class-name tables of the detectors and the mapping of a configured class list onto them.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace canyon::vision {

/// The 80 COCO classes in darknet order (models/coco.names), with the modern COCO spellings
/// ("motorcycle", "airplane", "couch", "tv", ...).
const std::vector<std::string>& cocoClassNames();

/// The 20 classes of the Cityscapes ENet model, in OpenCV's enet-classes.txt order (index 0 is
/// "unlabeled"); lower case.
const std::vector<std::string>& cityscapesClassNames();

/// Lower case, with darknet's old COCO spellings mapped to the modern ones (motorbike ->
/// motorcycle, aeroplane -> airplane, sofa -> couch, tvmonitor -> tv, ...), so that a class list
/// can be written either way.
std::string canonicalClassName(std::string_view name);

/// One name per non-empty line (trailing whitespace removed). Throws InputError naming the file.
std::vector<std::string> readClassNames(const std::filesystem::path& file);

/// flags[i] is true where class_names[i] is in `wanted` (compared by canonical name). Throws
/// UsageError naming `key` when an entry of `wanted` matches no class: a misspelt class would
/// otherwise silently never be masked.
std::vector<bool> classFlags(const std::vector<std::string>& class_names,
                             const std::vector<std::string>& wanted, const std::string& key);

}  // namespace canyon::vision
