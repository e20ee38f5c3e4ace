// De-noising of a raw event chain (Aksoy, Tamosiunaite, Wörgötter, appendix A): the manipulator and
// the primary object chosen by the similarity of the rows to [A N T ... T N A] (eq. A.1) and by their
// touching frequency, rows of the manipulator touching other objects removed (rule 2), segments not
// interacting with the manipulator or the primary object removed (rule 3), repeated columns dropped.
// Each step is a function so tests can check it; denoise() runs them in order. Choices where the
// paper is ambiguous: components/sec/README.md ("Choices").
#pragma once

#include <smx/sec/extract.h>
#include <smx/sec/sec.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace smx::sec {

// Eq. A.1 compressed (appendix B): AN NT TN NA.
std::vector<Relation> manipulationPattern(); // A N T N A, whose compressed form is that of eq. A.1
// The appendix B row similarity (eq. B.1-B.2) of the compressed row with the compressed eq. A.1.
double patternSimilarity(const std::vector<Relation>& row);
size_t touchingCount(const std::vector<Relation>& row);
// The row "taken as the best candidate for the manipulator and the primary object": the highest
// patternSimilarity, ties broken by the most T entries, then by the lowest row index. nullopt when
// the chain has no rows.
std::optional<size_t> manipulatorRow(const Sec& s);

// Columns at which a segment is seen: from `segments` (keyFrameSegments of the graphs the chain was
// extracted from) when given, else wherever some row with the segment is not A (README, Choices).
std::vector<bool> presence(const Sec& s, uint32_t segment, const KeyFrameSegments* segments = nullptr);

struct Roles
{
    uint32_t manipulator = 0;
    uint32_t primary_object = 0;
};
// Of the pair of row `row`, the manipulator is the segment that appears later ("rule 5 constrains the
// manipulator to appear in the scene later"); ties: the one that leaves earlier, then the one absent
// in more columns, then the pair's first segment.
Roles rolesOfRow(const Sec& s, size_t row, const KeyFrameSegments* segments = nullptr);

// Rule 2: rows pairing the manipulator with a segment other than the primary object that hold a T.
Sec removeManipulatorTouchingOthers(const Sec& s, const Roles& roles);
// Rule 3: the secondary objects are the segments touching (a T in their row) the manipulator or the
// primary object; the supporters (section 4.2) those touching a secondary object; rows with a segment
// that is none of manipulator, primary, secondary or supporter are removed.
Sec removeNonInteractingSegments(const Sec& s, const Roles& roles, std::vector<uint32_t>* secondary = nullptr,
                                 std::vector<uint32_t>* supporters = nullptr);
// A column equal to the column before it is dropped (the first key frame of each run is kept).
Sec dropRepeatedColumns(const Sec& s);

struct DenoiseResult
{
    Sec sec;
    std::optional<Roles> roles; // nullopt when the raw chain had no row
    std::vector<uint32_t> secondary_objects;
    std::vector<uint32_t> supporters; // touching a secondary object (section 4.2)
};
// removeStaticRows (section 3.3), manipulatorRow + rolesOfRow, removeManipulatorTouchingOthers,
// removeNonInteractingSegments, dropRepeatedColumns.
// `segments`: as for presence(); its size must equal raw.columnCount() (std::invalid_argument).
DenoiseResult denoise(const Sec& raw, const KeyFrameSegments* segments = nullptr);

} // namespace smx::sec
