// The fewest bytes one element of an LCM array can take on the wire, for the
// generated decoders as proto_lcm/harden_decoders.py hardens them: an array whose
// count, times this, is more than the bytes left in the message is refused before
// it is sized. A number takes its size; a string at least its int32 length and its
// NUL; a struct what it encodes to with every array empty and every string "".
#pragma once

#include <string>
#include <type_traits>

namespace troupe_lcm_wire {

template <class Element>
int minimum_bytes() {
    if constexpr (std::is_arithmetic_v<Element>) {
        return static_cast<int>(sizeof(Element));  // int8_t ... double: as LCM encodes them
    } else if constexpr (std::is_same_v<Element, std::string>) {
        return 4 + 1;
    } else {
        static_assert(requires { Element{}._getEncodedSizeNoHash(); },
                      "an LCM array of arrays: a row may be empty, so no count of rows is bounded by the bytes left");
        static const int empty = Element{}._getEncodedSizeNoHash();
        return empty > 0 ? empty : 1;
    }
}

}  // namespace troupe_lcm_wire
