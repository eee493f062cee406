#pragma once

// ALOHA's finger links, which both tasks' rewards read contacts of.

#include <string>
#include <vector>

namespace rsim::embodiments::aloha {

inline const std::vector<std::string> kLeftFingers = {"left/left_finger_link",
                                                      "left/right_finger_link"};
inline const std::vector<std::string> kRightFingers = {"right/left_finger_link",
                                                       "right/right_finger_link"};

}  // namespace rsim::embodiments::aloha
