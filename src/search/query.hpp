#pragma once
/// The parts of one query every planner shares (private to src/search): the
/// endpoint and field checks and their messages, the result's reset and
/// completion, the escape zones carved for one query, and plan_checked(), which
/// runs a registry row between them.
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/format.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/search/planner_registry.hpp"
#include "chargenav/search/workspace.hpp"

namespace chargenav::detail {

/// The one number formatter of messages (core/format.hpp), 17 digits.
inline std::string num(double v) { return fmt_g(v, 17); }
/// "(x,y)" of a cell.
std::string cell_str(Cell c);

/// The parts of a query that do not depend on the planner.
struct QueryContext {
  const GridMap* map = nullptr;           ///< the map as given (endpoint checks, cell centres)
  const GridMap* search_grid = nullptr;   ///< what the planner searches: the map or its configuration space
  const MapFields* fields = nullptr;      ///< Ob and E (rows with needs_fields)
  const DistanceField* clearance = nullptr;  ///< R > 0 only
  const PlannerRow* row = nullptr;        ///< the planner
  bool endpoint_errors_as_results = false;  ///< QueryInputs::endpoint_errors_as_results
};

/// Throws InvalidInput unless `fields` hold what `opt`'s planner reads (Ob and E when
/// `needs`, its row's needs_fields), for this map's size.
void check_fields(const GridMap& map, const MapFields* fields, const SearchOptions& opt, bool needs);
/// Refuses fields recorded for another map (MapFields::map_fingerprint), once per
/// Planner or one-shot query (O(W*H)).
void check_fields_belong(const GridMap& map, const MapFields* fields);

/// The clearance field a radius-R query reads: the caller's (MapFields::compute
/// fills it) or, when absent, one computed into `own`; null for R = 0.
const DistanceField* clearance_for(const GridMap& map, const MapFields* fields, const SearchOptions& opt,
                                   std::optional<DistanceField>& own);

/// One query into `r` (reset here, after every check that can throw: a throw leaves r as it was).
void plan_checked(const QueryContext& q, const SearchOptions& opt, Cell start, Cell goal, SearchWorkspace& ws,
                  PlanResult& r);

/// The length (m) of a path of neighbouring cells, summed in path order with the
/// engine's move lengths (res, res * sqrt 2), so a length-cost planner's
/// length_m == cost exactly.
double move_length_sum(const GridMap& map, const std::vector<Cell>& cells) noexcept;

/// Lets the escape zones of start and goal into a configuration space for one
/// query and blocks them again afterwards (RAII), so a Planner's space is reused.
class CarveGuard {
 public:
  CarveGuard(GridMap& cspace, const GridMap& map, const SearchOptions& opt, Cell start, Cell goal);
  ~CarveGuard();
  CarveGuard(const CarveGuard&) = delete;
  CarveGuard& operator=(const CarveGuard&) = delete;

 private:
  GridMap& cs_;
  std::vector<Cell> carved_;
};

}  // namespace chargenav::detail
