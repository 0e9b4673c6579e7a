// The words of a joint name, shared by mirroring (left/right pairs) and retargeting (humanoid
// bones by name): "mixamorig:LeftForeArm" -> mixamorig, Left, Fore, Arm; "lowerarm_l" ->
// lowerarm, l; "forearm.L" -> forearm, L; "b_l_forearm" -> b, l, forearm; "Bip01 L Forearm" ->
// Bip, 01, L, Forearm.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sa {

struct NameWord {
  size_t begin = 0, size = 0;  // a span of the name
};

// Splits at `_ . : - |` and spaces, between a lower-case letter and an upper-case one
// ("LeftHand"), before the last capital of a run that starts a word ("LArm" -> L, Arm) and at
// digit boundaries ("Bip01", "Index1").
std::vector<NameWord> name_word_spans(const std::string& name);

// The words, lower-cased.
std::vector<std::string> name_words(const std::string& name);

std::string to_lower(std::string s);

// +1 for a left word (l, left in any case), -1 for a right one, 0 otherwise.
int side_of_word(const std::string& word);

}  // namespace sa
