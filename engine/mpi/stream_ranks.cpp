// peel-mpi's streaming run across ranks (docs/mpi.md): the first pass reduced
// across ranks, the blocks owned in contiguous runs balanced by point count,
// points routed to the owners of their block and halo blocks with
// MPI_Alltoallv, each rank peeling its blocks and fetching the block lists its
// regrown windows need in request and reply rounds, and rank 0 finishing every
// block in block order with the streaming path's own code (an ordered gather).
#include "engine/mpi/stream_ranks.hpp"

#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <sstream>


#include "engine/pipeline/arena.hpp"
#include "engine/pipeline/stages.hpp"
#include "engine/stream/block_peel.hpp"
#include "engine/stream/blocks.hpp"
#include "engine/stream/hull_candidates.hpp"
#include "engine/stream/spill.hpp"
#include "engine/stream/stream_run.hpp"
#include "engine/tile/grid.hpp"
#include "engine/triangulate/hull.hpp"

namespace peel::detail::mpi {
namespace {

using namespace peel::detail::stream;

constexpr int kTagBlock = 21;
constexpr std::size_t kPageBufferBytes = std::size_t{64} << 20;  // all page buffers of a rank together
constexpr std::size_t kRoutePointsMin = std::size_t{1} << 16;    // points buffered before a routing round, at least
constexpr std::size_t kRoutePointsMax = std::size_t{1} << 22;

// A point on its way to another rank, in 20 bytes: the receiver finds the
// lists it goes to (its block's, the halo lists of blocks there) from its coordinates.
#pragma pack(push, 4)
struct Routed {
    Point xy;
    PointId id;
};
#pragma pack(pop)
static_assert(sizeof(Routed) == 20);

// This rank's failure, if any: its message, and whether it is a usage error.
struct Failure {
    bool failed = false;
    bool usage = false;
    bool degenerate = false;  // NotTileable where only the in-memory path applies
    std::string message;
};

// Runs step, recording what it throws (after a failure, steps are skipped).
template <class Step>
void guarded(Failure& f, Step step) {
    if (f.failed) return;
    try {
        step();
    } catch (const NotTileable&) {
        f.degenerate = true;
    } catch (const InvalidOption& e) {  // a usage error (the CLI's UsageError is one)
        f = Failure{true, true, false, e.what()};
    } catch (const std::bad_alloc&) {
        f = Failure{true, false, false, "out of memory"};
    } catch (const std::exception& e) {
        f = Failure{true, false, false, e.what()};
    }
}

int rank_of_world() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int size_of_world() {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

// Throws RanksFailed on every rank when a rank failed: the message of the lowest failing rank
// (shares are in input order, so for bad input that is the error peel meets first).
void agree(const Failure& f) {
    const int ranks = size_of_world();
    const int mine = f.failed ? rank_of_world() : ranks;
    int first = ranks;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == ranks) return;
    int head[2] = {f.usage ? 1 : 0, static_cast<int>(f.message.size())};
    MPI_Bcast(head, 2, MPI_INT, first, MPI_COMM_WORLD);
    std::string message = f.message;
    message.resize(static_cast<std::size_t>(head[1]));
    MPI_Bcast(message.data(), head[1], MPI_CHAR, first, MPI_COMM_WORLD);
    throw RanksFailed(message, head[0] != 0);
}

// True on every rank when any rank says so.
bool any_rank(bool mine) {
    int in = mine ? 1 : 0;
    int out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out != 0;
}

// Sums a count over the ranks.
std::uint64_t sum_over_ranks(std::uint64_t mine) {
    std::uint64_t out = 0;
    MPI_Allreduce(&mine, &out, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    return out;
}

using Visit = std::function<void(std::span<const Point>)>;

// A share's end before its count is known: the whole input.
constexpr std::uint64_t kWholeInput = std::numeric_limits<std::uint64_t>::max();

// One rank's share: ids [first, last), and the scan that visits their points in order.
struct Share {
    std::uint64_t first = 0, last = 0;
    std::function<void(const Visit&)> scan;
};

// The share of ids [r·n/N, (r+1)·n/N) of n points, read by record range.
Share share_of(const ShareInput& input, std::uint64_t n, int rank, int ranks) {
    const std::uint64_t first = n * std::uint64_t(rank) / std::uint64_t(ranks);
    const std::uint64_t last = n * std::uint64_t(rank + 1) / std::uint64_t(ranks);
    return {first, last, [&input, first, last](const Visit& visit) { input.scan(first, last, visit); }};
}

// The share of this rank's part of inputs split by bytes: the parts count
// their lines and units, an exclusive scan over the ranks places each after
// the lower ranks' (line numbers and ids continue as in one reading), and its
// points follow theirs.
Share share_of_part(SharePart& part) {
    std::vector<std::uint64_t> counts = part.count();
    std::vector<std::uint64_t> before(counts.size(), 0), totals(counts.size(), 0);
    const int size = static_cast<int>(counts.size());
    MPI_Exscan(counts.data(), before.data(), size, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (rank_of_world() == 0) std::fill(before.begin(), before.end(), 0);  // MPI_Exscan leaves rank 0's undefined
    MPI_Allreduce(counts.data(), totals.data(), size, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    const std::uint64_t points = part.place(before, totals);
    std::uint64_t first = 0;
    MPI_Exscan(&points, &first, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (rank_of_world() == 0) first = 0;
    return {first, first + points, [&part](const Visit& visit) { part.scan(visit); }};
}

// Reduces the ranks' first passes: the count, the bounds, and the octagon of
// every rank's extremes (the same on every rank).
FirstPass reduce_first_pass(const FirstPass& local, const std::vector<Point>& extremes) {
    FirstPass pass;
    pass.points = sum_over_ranks(local.points);
    const double mine[4] = {local.bounds.min_x, local.bounds.min_y, -local.bounds.max_x, -local.bounds.max_y};
    double all[4];
    MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    pass.bounds = Bounds{all[0], all[1], -all[2], -all[3]};
    const int ranks = size_of_world();
    const int count = static_cast<int>(2 * extremes.size());
    std::vector<int> counts(ranks), at(ranks, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 1; r < ranks; ++r) at[r] = at[r - 1] + counts[r - 1];
    std::vector<Point> every(static_cast<std::size_t>(at[ranks - 1] + counts[ranks - 1]) / 2);
    MPI_Allgatherv(extremes.data(), count, MPI_DOUBLE, every.data(), counts.data(), at.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    pass.octagon = convex_ring(extreme_points(every));
    return pass;
}

// The input-changed error of a pass that found other points than the first.
std::runtime_error input_changed() { return std::runtime_error("the input changed between the streaming path's passes"); }

// The counting pass over this rank's share: the points per block, the
// occupied cells, and the hull candidates.
void count_pass(const Share& share, Blocks& blocks, std::vector<std::uint64_t>& counts, HullCandidates& candidates) {
    const Grid& g = blocks.occupancy.grid;
    ChunkCells cells;
    std::uint64_t next_id = share.first;
    share.scan([&](std::span<const Point> chunk) {
        if (chunk.size() > share.last - next_id) throw input_changed();
        cells.locate(g, candidates, chunk);
        for (std::size_t i = 0; i < chunk.size(); ++i, ++next_id) {
            blocks.occupancy.mark(blocks.occupancy.cell(cells.column[i], cells.row[i]));
            ++counts[blocks.block_of(cells.column[i], cells.row[i])];
            if (cells.candidate[i]) candidates.add(chunk[i], static_cast<PointId>(next_id));
        }
        candidates.reduce_when_large();
    });
    if (next_id != share.last) throw input_changed();
}

// Makes the occupancy and the block counts the union and sum over the ranks.
void reduce_occupancy(Blocks& blocks, std::vector<std::uint64_t>& counts) {
    std::vector<std::uint64_t>& bits = blocks.occupancy.bits;
    MPI_Allreduce(MPI_IN_PLACE, bits.data(), static_cast<int>(bits.size()), MPI_UINT64_T, MPI_BOR, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, counts.data(), static_cast<int>(counts.size()), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
}

// Gathers every rank's hull candidates (each reduced to its own hull first) on every rank.
HullCandidates gather_candidates(HullCandidates& local, const std::vector<Point>& octagon) {
    local.reduce();
    const int ranks = size_of_world();
    const int count = static_cast<int>(local.points().size());
    std::vector<int> counts(ranks), at(ranks, 0), doubles(ranks), double_at(ranks, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 0; r < ranks; ++r) doubles[r] = 2 * counts[r];
    for (int r = 1; r < ranks; ++r) {
        at[r] = at[r - 1] + counts[r - 1];
        double_at[r] = double_at[r - 1] + doubles[r - 1];
    }
    const auto total = static_cast<std::size_t>(at[ranks - 1] + counts[ranks - 1]);
    std::vector<Point> xy(total);
    std::vector<PointId> ids(total);
    MPI_Allgatherv(local.points().data(), 2 * count, MPI_DOUBLE, xy.data(), doubles.data(), double_at.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    MPI_Allgatherv(local.ids().data(), count, MPI_UINT32_T, ids.data(), counts.data(), at.data(), MPI_UINT32_T,
                   MPI_COMM_WORLD);
    HullCandidates all(octagon);
    for (std::size_t k = 0; k < total; ++k) all.add(xy[k], ids[k]);
    return all;
}

// Which rank owns each block: contiguous runs in block order, each about the same number of points.
std::vector<int> block_owners(std::span<const std::uint64_t> counts, int ranks) {
    std::uint64_t total = 0;
    for (std::uint64_t c : counts) total += c;
    std::vector<int> owners(counts.size(), 0);
    std::uint64_t before = 0;
    for (std::size_t b = 0; b < counts.size(); ++b) {
        const double middle = double(before) + double(counts[b]) / 2.0;
        const double at = total ? middle * double(ranks) / double(total) : 0.0;
        owners[b] = std::min(ranks - 1, static_cast<int>(at));
        if (b > 0) owners[b] = std::max(owners[b], owners[b - 1]);
        before += counts[b];
    }
    return owners;
}

// A rank's blocks [first, last) and the page stores of their lists, one a
// sending rank (lists in id order within each; the stores in rank order hold
// ascending ids), and the stores of the lists fetched from other ranks.
class RankLists {
public:
    RankLists(const std::string& folder, const Blocks& blocks, const std::vector<int>& owners, int rank, int ranks)
        : folder_(folder), grid_(blocks), blocks_(blocks.count()), owners_(owners) {
        first_ = static_cast<std::size_t>(std::lower_bound(owners.begin(), owners.end(), rank) - owners.begin());
        last_ = static_cast<std::size_t>(std::upper_bound(owners.begin(), owners.end(), rank) - owners.begin());
        for (int r = 0; r < ranks; ++r)
            from_.push_back(std::make_unique<PageStore>(folder, 2 * owned(), kPageBufferBytes / std::size_t(ranks)));
    }

    std::size_t first() const { return first_; }
    std::size_t last() const { return last_; }
    std::size_t owned() const { return last_ - first_; }
    int owner(std::size_t list) const { return owners_[list < blocks_ ? list : list - blocks_]; }
    bool local(std::size_t list) const {
        const std::size_t b = list < blocks_ ? list : list - blocks_;
        return b >= first_ && b < last_;
    }
    // True when every point of the window's cells is here (its blocks' or fetched).
    bool ready(const LoadedCells& cells) const {
        bool all = true;
        for_each_occupied_cell(grid_, cells, [&](std::size_t c, std::size_t b) { all = all && (local(b) || fetched(c)); });
        return all;
    }
    // Adds the occupied cells of the window that are neither in blocks here nor fetched, by the owner of their block.
    void add_needed(const LoadedCells& cells, std::vector<std::vector<std::uint64_t>>& by_owner) const {
        for_each_occupied_cell(grid_, cells, [&](std::size_t c, std::size_t b) {
            if (!local(b) && !fetched(c)) by_owner[std::size_t(owners_[b])].push_back(c);
        });
    }

    // Adds a point routed from rank `from` to the lists here it belongs to: its block's, and the halo lists
    // of the blocks here within the halo distance.
    void add(int from, const Routed& r) {
        PageStore& store = *from_[std::size_t(from)];
        const SpilledPoint p{r.xy, r.id};
        const std::uint32_t x = grid_.occupancy.grid.column(r.xy.x), y = grid_.occupancy.grid.row(r.xy.y);
        const std::size_t own = grid_.block_of(x, y);
        if (local(own)) store.add(local_index(own), p);
        grid_.for_each_halo_block(x, y, own, [&](std::size_t b) {
            if (local(b)) store.add(local_index(blocks_ + b), p);
        });
    }
    // Writes out the routed points' last pages.
    void flush() {
        for (auto& store : from_) store->flush();
    }
    // Keeps the points of the cells fetched in one round (each block's in id order, as their owners
    // send them), merged by id with those fetched before from the same blocks.
    void add_fetched(const std::vector<Routed>& points, const std::vector<std::uint64_t>& cells) {
        for (std::uint64_t c : cells) fetched_cells_[c / 64] |= std::uint64_t{1} << (c % 64);
        std::map<std::size_t, std::vector<SpilledPoint>> by_block;
        for (const Routed& r : points) by_block[grid_.block_of(r.xy)].push_back(SpilledPoint{r.xy, r.id});
        if (by_block.empty()) return;
        auto store = std::make_unique<PageStore>(folder_, blocks_, kPageBufferBytes);
        const auto by_id = [](const SpilledPoint& l, const SpilledPoint& r) { return l.id < r.id; };
        for (auto& [b, fresh] : by_block) {
            std::vector<SpilledPoint> before = fetched_points(b), merged;
            std::merge(before.begin(), before.end(), fresh.begin(), fresh.end(), std::back_inserter(merged), by_id);
            for (const SpilledPoint& p : merged) store->add(b, p);
        }
        store->flush();
        for (const auto& entry : by_block) fetched_[entry.first] = fetched_stores_.size();
        fetched_stores_.push_back(std::move(store));
    }
    // The block lists as the windows read them.
    BlockLists block_lists() {
        return {[this](std::size_t list) {
            std::vector<ListPart> parts;
            if (!local(list)) {
                if (const auto at = fetched_.find(list); at != fetched_.end())
                    parts.push_back({fetched_stores_[at->second].get(), list});
                return parts;
            }
            for (auto& store : from_) parts.push_back({store.get(), local_index(list)});
            return parts;
        }};
    }
    std::uint64_t bytes() const {
        std::uint64_t total = 0;
        for (const auto& store : from_) total += store->bytes();
        for (const auto& store : fetched_stores_) total += store->bytes();
        return total;
    }

private:
    bool fetched(std::size_t c) const { return (fetched_cells_[c / 64] >> (c % 64)) & 1; }
    // The points fetched so far from block b, ascending id.
    std::vector<SpilledPoint> fetched_points(std::size_t b) const {
        std::vector<SpilledPoint> points;
        const auto at = fetched_.find(b);
        if (at == fetched_.end()) return points;
        const PageStore& store = *fetched_stores_[at->second];
        store.read(b, 0, store.pages(b), [&](std::span<const SpilledPoint> page) { points.insert(points.end(), page.begin(), page.end()); });
        return points;
    }

    std::size_t local_index(std::size_t list) const {
        return list < blocks_ ? list - first_ : owned() + (list - blocks_ - first_);
    }

    std::string folder_;
    const Blocks& grid_;
    std::size_t blocks_;
    const std::vector<int>& owners_;
    std::size_t first_ = 0, last_ = 0;
    std::vector<std::unique_ptr<PageStore>> from_;
    std::vector<std::uint64_t> fetched_cells_ = std::vector<std::uint64_t>(grid_.occupancy.bits.size(), 0);
    std::map<std::size_t, std::size_t> fetched_;  // block -> the store in fetched_stores_ of its fetched points
    std::vector<std::unique_ptr<PageStore>> fetched_stores_;
};

// The MPI type of a Routed.
MPI_Datatype routed_type() {
    static MPI_Datatype type = [] {
        MPI_Datatype t;
        MPI_Type_contiguous(sizeof(Routed), MPI_BYTE, &t);
        MPI_Type_commit(&t);
        return t;
    }();
    return type;
}

// Sends out[r] to every rank r and returns what each rank sent here, by rank (one MPI_Alltoallv).
std::vector<std::vector<Routed>> exchange(std::vector<std::vector<Routed>>& out, RankStats& mine) {
    const int ranks = size_of_world();
    std::vector<int> send(ranks), receive(ranks), send_at(ranks, 0), receive_at(ranks, 0);
    for (int r = 0; r < ranks; ++r) send[r] = static_cast<int>(out[std::size_t(r)].size());
    MPI_Alltoall(send.data(), 1, MPI_INT, receive.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 1; r < ranks; ++r) {
        send_at[r] = send_at[r - 1] + send[r - 1];
        receive_at[r] = receive_at[r - 1] + receive[r - 1];
    }
    std::vector<Routed> flat;
    flat.reserve(static_cast<std::size_t>(send_at[ranks - 1] + send[ranks - 1]));
    for (auto& part : out) {
        flat.insert(flat.end(), part.begin(), part.end());
        part.clear();
    }
    std::vector<Routed> got(static_cast<std::size_t>(receive_at[ranks - 1] + receive[ranks - 1]));
    MPI_Alltoallv(flat.data(), send.data(), send_at.data(), routed_type(), got.data(), receive.data(), receive_at.data(),
                  routed_type(), MPI_COMM_WORLD);
    std::vector<std::vector<Routed>> by_rank(static_cast<std::size_t>(ranks));
    for (int r = 0; r < ranks; ++r) {
        const auto from = got.begin() + receive_at[r];
        by_rank[std::size_t(r)].assign(from, from + receive[r]);
        if (r == rank_of_world()) continue;
        mine.points_received += std::uint64_t(receive[r]);
        mine.bytes_received += std::uint64_t(receive[r]) * sizeof(Routed);
        mine.points_sent += std::uint64_t(send[r]);
        mine.bytes_sent += std::uint64_t(send[r]) * sizeof(Routed);
    }
    return by_rank;
}

// The route pass: every point of this rank's share goes to the owner of its
// block and of each block whose halo holds it, in rounds of bounded size.
// Collective to the end even when this rank fails (the failure is recorded).
void route_pass(const Share& share, const Blocks& blocks, RankLists& lists,
                const StreamOptions& options, Failure& failure, RankStats& mine) {
    const int rank = rank_of_world();
    const int ranks = size_of_world();
    const std::size_t round_points = std::clamp<std::size_t>(options.memory_mb * (std::size_t{1} << 20) / 8 / sizeof(Routed),
                                                             kRoutePointsMin, kRoutePointsMax);
    std::vector<std::vector<Routed>> out(static_cast<std::size_t>(ranks));
    std::size_t buffered = 0;
    std::vector<int> to;  // the ranks a point goes to, each once
    const auto send = [&](const Routed& r) {
        for (int owner : to) {
            if (owner == rank) {
                lists.add(rank, r);
                continue;
            }
            out[std::size_t(owner)].push_back(r);
            ++buffered;
        }
    };
    // One round: what is buffered goes out, what comes in goes to the stores; true when every rank is done.
    const auto round = [&](bool done) {
        std::vector<std::vector<Routed>> got = exchange(out, mine);
        buffered = 0;
        guarded(failure, [&] {
            for (int from = 0; from < ranks; ++from)
                for (const Routed& r : got[std::size_t(from)]) lists.add(from, r);
        });
        return !any_rank(!done);
    };
    const Grid& g = blocks.occupancy.grid;
    std::uint64_t next_id = share.first;
    guarded(failure, [&] {
        share.scan([&](std::span<const Point> chunk) {
            if (chunk.size() > share.last - next_id) throw input_changed();
            for (const Point& p : chunk) {
                const std::uint32_t x = g.column(p.x), y = g.row(p.y);
                const std::size_t own = blocks.block_of(x, y);
                to.assign(1, lists.owner(own));
                blocks.for_each_halo_block(x, y, own, [&](std::size_t b) {
                    const int owner = lists.owner(b);
                    if (std::find(to.begin(), to.end(), owner) == to.end()) to.push_back(owner);
                });
                send(Routed{p, static_cast<PointId>(next_id++)});
            }
            if (buffered >= round_points) round(false);
        });
        if (next_id != share.last) throw input_changed();
    });
    while (!round(true)) {
    }
    guarded(failure, [&] { lists.flush(); });
}

// A finished block as rank 0 receives it: its choices and, with curves, its own points.
std::vector<char> block_record(std::size_t b, const BlockChoices& c, const std::vector<SpilledPoint>& owned) {
    const std::uint64_t head[8] = {b,
                                   c.vertices,
                                   c.duplicates,
                                   c.edges.size(),
                                   c.edge_xy.size(),
                                   c.cross.size(),
                                   c.duplicates_of_block.size(),
                                   owned.size()};
    std::vector<char> bytes(sizeof head);
    std::memcpy(bytes.data(), head, sizeof head);
    const auto put = [&](const auto& items) {
        const std::size_t at = bytes.size();
        const std::size_t n = items.size() * sizeof(items[0]);
        bytes.resize(at + n);
        if (n) std::memcpy(bytes.data() + at, items.data(), n);
    };
    put(c.edges);
    put(c.edge_xy);
    put(c.cross);
    put(c.duplicates_of_block);
    put(owned);
    return bytes;
}

// The block, its choices and own points of a record.
std::size_t read_block_record(const std::vector<char>& bytes, BlockChoices& c, std::vector<SpilledPoint>& owned) {
    std::uint64_t head[8];
    if (bytes.size() < sizeof head) throw std::runtime_error("peel-mpi: a block record is cut short");
    std::memcpy(head, bytes.data(), sizeof head);
    c.vertices = head[1];
    c.duplicates = head[2];
    std::size_t at = sizeof head;
    const auto take = [&](auto& items, std::uint64_t n) {
        items.resize(n);
        const std::size_t size = n * sizeof(items[0]);
        if (at + size > bytes.size()) throw std::runtime_error("peel-mpi: a block record is cut short");
        if (size) std::memcpy(items.data(), bytes.data() + at, size);
        at += size;
    };
    take(c.edges, head[3]);
    take(c.edge_xy, head[4]);
    take(c.cross, head[5]);
    take(c.duplicates_of_block, head[6]);
    take(owned, head[7]);
    return head[0];
}

// Block records kept in a spill file until rank 0 takes them, in block order.
class BlockRecords {
public:
    explicit BlockRecords(const std::string& folder) : file_(folder) {}
    void add(std::size_t b, const std::vector<char>& bytes) {
        at_[b] = {file_.append(bytes.data(), bytes.size()), bytes.size()};
    }
    std::vector<char> take(std::size_t b) const {
        const auto [offset, size] = at_.at(b);
        std::vector<char> bytes(size);
        file_.read(offset, bytes.data(), size);
        return bytes;
    }
    std::uint64_t bytes() const { return file_.size(); }

private:
    SpillFile file_;
    std::map<std::size_t, std::pair<std::uint64_t, std::size_t>> at_;
};

// One rank's peeling: its blocks' states, stepped until each is decided.
struct RankPeel {
    const PeelContext& context;
    RankLists& lists;
    BlockRecords& records;
    bool with_curves;
    StreamStats local;  // windows, regrown, window points
    std::vector<BlockPeel> waiting;
    std::map<std::size_t, std::vector<SpilledPoint>> owned;  // with curves: the waiting blocks' own points

    // Steps a block as far as the lists here allow; a finished one goes to the records.
    void advance(BlockPeel state) {
        const auto ready = [&](const LoadedCells& cells) { return lists.ready(cells); };
        if (!advance_block_peel(state, context, local, ready)) {
            waiting.push_back(std::move(state));
            return;
        }
        add_mutual_deferred(state.choices);
        std::vector<SpilledPoint> points;
        if (with_curves) {
            points = std::move(owned[state.block]);
            owned.erase(state.block);
        }
        records.add(state.block, block_record(state.block, state.choices, points));
    }

    // Starts every block this rank owns that holds points.
    void start(std::span<const std::uint64_t> counts) {
        for (std::size_t b = lists.first(); b < lists.last(); ++b) {
            if (counts[b] == 0) continue;
            Window w = first_window(context.blocks, context.lists, b);
            if (with_curves) owned[b] = owned_points(w);
            advance(start_block_peel(context.blocks, b, std::move(w)));
        }
    }

    // The cells the waiting windows need from other ranks, by owner.
    std::vector<std::vector<std::uint64_t>> wanted(int ranks) const {
        std::vector<std::vector<std::uint64_t>> by_owner(static_cast<std::size_t>(ranks));
        for (const BlockPeel& s : waiting) lists.add_needed(s.to_load, by_owner);
        for (auto& part : by_owner) {
            std::sort(part.begin(), part.end());
            part.erase(std::unique(part.begin(), part.end()), part.end());
        }
        return by_owner;
    }

    // Steps every waiting block again.
    void resume() {
        std::vector<BlockPeel> again;
        again.swap(waiting);
        for (BlockPeel& s : again) advance(std::move(s));
    }
};

// Sends each rank the cells wanted from it; returns the cells each rank wants from this one.
std::vector<std::vector<std::uint64_t>> exchange_requests(const std::vector<std::vector<std::uint64_t>>& want,
                                                          RankStats& mine) {
    const int ranks = size_of_world();
    std::vector<int> send(ranks), receive(ranks), send_at(ranks, 0), receive_at(ranks, 0);
    std::vector<std::uint64_t> flat;
    for (int r = 0; r < ranks; ++r) {
        send[r] = static_cast<int>(want[std::size_t(r)].size());
        flat.insert(flat.end(), want[std::size_t(r)].begin(), want[std::size_t(r)].end());
    }
    MPI_Alltoall(send.data(), 1, MPI_INT, receive.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 1; r < ranks; ++r) {
        send_at[r] = send_at[r - 1] + send[r - 1];
        receive_at[r] = receive_at[r - 1] + receive[r - 1];
    }
    std::vector<std::uint64_t> got(static_cast<std::size_t>(receive_at[ranks - 1] + receive[ranks - 1]));
    MPI_Alltoallv(flat.data(), send.data(), send_at.data(), MPI_UINT64_T, got.data(), receive.data(), receive_at.data(),
                  MPI_UINT64_T, MPI_COMM_WORLD);
    std::vector<std::vector<std::uint64_t>> asked(static_cast<std::size_t>(ranks));
    for (int r = 0; r < ranks; ++r) {
        asked[std::size_t(r)].assign(got.begin() + receive_at[r], got.begin() + receive_at[r] + receive[r]);
        mine.bytes_sent += std::uint64_t(send[r]) * sizeof(std::uint64_t);
        mine.bytes_received += std::uint64_t(receive[r]) * sizeof(std::uint64_t);
    }
    return asked;
}

// The points of the cells each rank asked for (sorted), read from the lists
// of this rank's blocks: block by block, each in id order.
std::vector<std::vector<Routed>> replies(const std::vector<std::vector<std::uint64_t>>& asked, const Blocks& blocks,
                                         const BlockLists& lists) {
    const Grid& g = blocks.occupancy.grid;
    std::vector<std::vector<Routed>> out(asked.size());
    for (std::size_t r = 0; r < asked.size(); ++r) {
        std::vector<std::size_t> wanted_blocks;
        for (std::uint64_t c : asked[r]) wanted_blocks.push_back(blocks.block_of(std::uint32_t(c % g.nx), std::uint32_t(c / g.nx)));
        std::sort(wanted_blocks.begin(), wanted_blocks.end());
        wanted_blocks.erase(std::unique(wanted_blocks.begin(), wanted_blocks.end()), wanted_blocks.end());
        for (std::size_t b : wanted_blocks)
            for (const ListPart& part : lists.parts(b))
                part.store->read(part.list, 0, part.store->pages(part.list), [&](std::span<const SpilledPoint> page) {
                    for (const SpilledPoint& p : page)
                        if (std::binary_search(asked[r].begin(), asked[r].end(), std::uint64_t{g.cell_of(p.xy)}))
                            out[r].push_back(Routed{p.xy, p.id});
                });
    }
    return out;
}

// Peels this rank's blocks: as far as its own lists allow, then rounds that
// fetch the lists the waiting windows need from their owners, until no rank
// waits (windows only grow, so this ends) or a rank failed.
void peel_rank(RankPeel& peel, std::span<const std::uint64_t> counts, Failure& failure, RankStats& mine) {
    const int ranks = size_of_world();
    guarded(failure, [&] { peel.start(counts); });
    for (;;) {
        std::vector<std::vector<std::uint64_t>> want(static_cast<std::size_t>(ranks));
        guarded(failure, [&] { want = peel.wanted(ranks); });
        bool waits = false;
        for (const auto& part : want) waits = waits || !part.empty();
        const bool stop = failure.failed || failure.degenerate;
        int flags[2] = {waits ? 1 : 0, stop ? 1 : 0};
        MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        if (flags[1] || !flags[0]) return;
        ++mine.fetch_rounds;
        const std::vector<std::vector<std::uint64_t>> asked = exchange_requests(want, mine);
        std::vector<std::vector<Routed>> out(static_cast<std::size_t>(ranks));
        guarded(failure, [&] { out = replies(asked, peel.context.blocks, peel.context.lists); });
        const std::vector<std::vector<Routed>> got = exchange(out, mine);
        guarded(failure, [&] {
            std::vector<Routed> points;
            std::vector<std::uint64_t> fetched;
            for (int r = 0; r < ranks; ++r) {
                points.insert(points.end(), got[std::size_t(r)].begin(), got[std::size_t(r)].end());
                fetched.insert(fetched.end(), want[std::size_t(r)].begin(), want[std::size_t(r)].end());
            }
            mine.fetched_cells += fetched.size();
            peel.lists.add_fetched(points, fetched);
            peel.resume();
        });
    }
}

// Rank 0's end: every block's record in block order (its own from its spill
// file, the others' as their owners send them), finished with the streaming
// path's code, then the outputs merged or nested and handed to the sinks.
// The other ranks send their records in block order. Rank 0 receives every
// record even after a failure, so no rank waits forever.
void gather_blocks(const Blocks& blocks, std::span<const std::uint64_t> counts, const RankLists& lists,
                   const BlockRecords& records, const Sinks& sinks, const StreamOptions& options, StreamStats& stats,
                   StageClock& laps, Failure& failure, RankStats& mine) {
    const int rank = rank_of_world();
    if (rank != 0) {
        for (std::size_t b = lists.first(); b < lists.last(); ++b) {
            if (counts[b] == 0) continue;
            std::vector<char> bytes;
            guarded(failure, [&] { bytes = records.take(b); });  // an empty record fails on rank 0: no rank waits
            MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagBlock, MPI_COMM_WORLD);
            mine.bytes_sent += bytes.size();
            mine.gather_bytes += bytes.size();
        }
        return;
    }
    std::optional<RunOutputs> outputs;
    guarded(failure, [&] { outputs.emplace(spill_folder(options), sinks, options, blocks, counts, stats.points); });
    CrossChoices cross(blocks.count());
    std::uint64_t done = 0;
    for (std::size_t b = 0; b < blocks.count(); ++b) {
        if (counts[b] == 0) continue;
        std::vector<char> bytes;
        const int owner = lists.owner(b);
        if (owner == 0) {
            guarded(failure, [&] { bytes = records.take(b); });
        } else {
            MPI_Status status;
            MPI_Probe(owner, kTagBlock, MPI_COMM_WORLD, &status);
            int size = 0;
            MPI_Get_count(&status, MPI_BYTE, &size);
            bytes.resize(static_cast<std::size_t>(size));
            MPI_Recv(bytes.data(), size, MPI_BYTE, owner, kTagBlock, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            mine.bytes_received += bytes.size();
            mine.gather_bytes += bytes.size();
        }
        ++stats.blocks;
        guarded(failure, [&] {
            BlockChoices block;
            BlockCurveInput input;
            input.block = read_block_record(bytes, block, input.owned);
            FinishedBlock finished = match_block_choices(b, block, std::move(input), sinks.curves != nullptr, cross, blocks, stats);
            hand_on_block(finished, outputs->runs ? &*outputs->runs : nullptr, outputs->feed ? &*outputs->feed : nullptr, stats);
            done += counts[b];
            report_progress(options, 0.25 + (sinks.curves ? 0.5 : 0.65) * double(done) / double(stats.points));
        });
    }
    laps.lap("gather");
    guarded(failure, [&] { finish_outputs(*outputs, sinks, options, stats, laps); });
}

// Rank 0 runs the in-memory path on the whole input (degenerate input), the others wait.
void in_memory_on_rank_0(const ShareInput& input, const StreamOptions& options, const Sinks& sinks, StreamStats& stats) {
    Failure failure;
    if (rank_of_world() == 0)
        guarded(failure, [&] {
            const PointScan whole = [&](const std::function<void(std::span<const Point>)>& visit) {
                input.scan(0, kWholeInput, visit);
            };
            const std::size_t points = stats.points;
            stats = StreamStats{};
            stats.points = points;
            run_in_memory(whole, options, sinks, stats);
        });
    if (failure.degenerate) failure = Failure{true, false, false, "the in-memory path found the input degenerate"};
    agree(failure);
}

// This rank's peak resident memory in KiB.
std::uint64_t peak_rss_kb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_maxrss);
}

// Adds every rank's window counts into rank 0's stats.
void reduce_window_stats(const StreamStats& local, StreamStats& stats) {
    std::uint64_t sums[3] = {local.windows, local.regrown, local.window_points};
    std::uint64_t largest = local.largest_window;
    MPI_Reduce(rank_of_world() == 0 ? MPI_IN_PLACE : sums, sums, 3, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(rank_of_world() == 0 ? MPI_IN_PLACE : &largest, &largest, 1, MPI_UINT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
    stats.windows = sums[0];
    stats.regrown = sums[1];
    stats.window_points = sums[2];
    stats.largest_window = largest;
}

// Gathers every rank's numbers on rank 0.
RanksReport gather_report(const RankStats& mine) {
    constexpr int kFields = 13;
    const std::uint64_t fields[kFields] = {std::uint64_t(mine.rank), mine.share_points, mine.block_points,
                                           mine.blocks,    mine.points_sent,  mine.points_received,
                                           mine.bytes_sent, mine.bytes_received, mine.fetch_rounds,
                                           mine.fetched_cells, mine.windows,  peak_rss_kb(), mine.gather_bytes};
    std::ostringstream stages;
    stages.precision(9);
    for (const StageTime& t : mine.stages) stages << t.name << ' ' << t.seconds << '\n';
    const std::string text = stages.str();
    const int ranks = size_of_world();
    const bool root = rank_of_world() == 0;
    std::vector<std::uint64_t> all(root ? std::size_t(kFields * ranks) : 0);
    MPI_Gather(fields, kFields, MPI_UINT64_T, all.data(), kFields, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    const int length = static_cast<int>(text.size());
    std::vector<int> lengths(root ? ranks : 0), at(root ? ranks : 0, 0);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    for (int r = 1; root && r < ranks; ++r) at[r] = at[r - 1] + lengths[r - 1];
    std::string every(root ? std::size_t(at[ranks - 1] + lengths[ranks - 1]) : 0, '\0');
    MPI_Gatherv(text.data(), length, MPI_CHAR, every.data(), lengths.data(), at.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    RanksReport report;
    for (int r = 0; root && r < ranks; ++r) {
        const std::uint64_t* f = all.data() + r * kFields;
        RankStats s;
        s.rank = static_cast<int>(f[0]);
        s.share_points = f[1];
        s.block_points = f[2];
        s.blocks = f[3];
        s.points_sent = f[4];
        s.points_received = f[5];
        s.bytes_sent = f[6];
        s.bytes_received = f[7];
        s.fetch_rounds = f[8];
        s.fetched_cells = f[9];
        s.windows = f[10];
        s.peak_rss_kb = f[11];
        s.gather_bytes = f[12];
        std::istringstream in(every.substr(std::size_t(at[r]), std::size_t(lengths[r])));
        StageTime t;
        while (in >> t.name >> t.seconds) s.stages.push_back(t);
        report.ranks.push_back(std::move(s));
    }
    return report;
}

// Points per block: the streaming path's, but at most a share of the points
// that gives every rank a few blocks to balance (the output does not depend on it).
std::size_t rank_block_points(const StreamOptions& options, bool curves, std::size_t points, int ranks) {
    constexpr std::size_t kBlocksPerRank = 4;
    const std::size_t chosen = block_points_of(options, curves);
    if (options.block_points > 0 || ranks == 1) return chosen;
    return std::min(chosen, std::max<std::size_t>(std::size_t{1} << 16, points / (kBlocksPerRank * std::size_t(ranks))));
}

// One rank's run: its stages in order, each ending where the ranks agree
// that none failed.
class RankRun {
public:
    RankRun(const ShareInput& input, const StreamOptions& options, const Sinks& sinks)
        : input_(input), options_(options), sinks_(sinks), rank_(rank_of_world()), ranks_(size_of_world()),
          laps_(mine_.stages) {
        mine_.rank = rank_;
    }

    // The whole run; rank 0 gets the stats and every rank's report.
    StreamStats run(RanksReport& report) {
        const FirstPass pass = first_pass();
        std::optional<Blocks> blocks;
        try {
            if (pass.points >= 3) blocks = make_blocks(pass, rank_block_points(options_, curves(), pass.points, ranks_));
        } catch (const NotTileable&) {
        }
        std::optional<GlobalHull> hull;
        if (blocks) hull = count_and_hull(pass, *blocks);
        if (!hull || !route_and_peel(*blocks, *hull)) in_memory_on_rank_0(input_, options_, sinks_, stats_);
        report_progress(options_, 1.0);
        stats_.stages = mine_.stages;
        report = gather_report(mine_);
        return stats_;
    }

private:
    bool curves() const { return sinks_.curves != nullptr; }

    // This rank's share: by record range, or its part of the inputs' bytes
    // placed after the lower ranks' (a single rank: the whole input, whose
    // count its first pass finds, without counting lines first).
    void open_share() {
        if (input_.points) {
            share_ = share_of(input_, *input_.points, rank_, ranks_);
            return;
        }
        if (ranks_ == 1) {
            share_ = {0, kWholeInput, [this](const Visit& visit) { input_.scan(0, kWholeInput, visit); }};
            return;
        }
        part_ = input_.part(rank_, ranks_);
        share_ = share_of_part(*part_);
        laps_.lap("split");
    }

    // The first pass of every rank over its share, reduced.
    FirstPass first_pass() {
        open_share();
        FirstPass local;
        std::vector<Point> extremes;
        guarded(failure_, [&] {
            share_.scan([&](std::span<const Point> chunk) { add_to_first_pass(chunk, local, extremes); });
            if (share_.last == kWholeInput) share_.last = local.points;
            if (local.points != share_.last - share_.first) throw std::runtime_error("the input changed while it was read");
        });
        agree(failure_);
        mine_.share_points = share_.last - share_.first;
        const FirstPass pass = reduce_first_pass(local, extremes);
        if (pass.points > kMaxPoints) throw RanksFailed(TooManyPoints(pass.points, kMaxPoints).what(), true);
        stats_.points = pass.points;
        laps_.lap("bounds");
        report_progress(options_, 0.1);
        return pass;
    }

    // The counting pass: the block counts and occupancy of all ranks, and the global hull (none: degenerate).
    std::optional<GlobalHull> count_and_hull(const FirstPass& pass, Blocks& blocks) {
        counts_.assign(blocks.count(), 0);
        HullCandidates candidates(pass.octagon);
        guarded(failure_, [&] { count_pass(share_, blocks, counts_, candidates); });
        agree(failure_);
        reduce_occupancy(blocks, counts_);
        laps_.lap("count");
        HullCandidates all = gather_candidates(candidates, pass.octagon);
        std::optional<GlobalHull> hull;
        try {
            hull = all.hull();
        } catch (const NotTileable&) {
            return std::nullopt;
        }
        stats_.hull_vertices = hull->vertices.size();
        laps_.lap("hull");
        return hull;
    }

    // Routes the points to their blocks' owners, peels every rank's blocks and
    // gathers them on rank 0; false when a window is degenerate on the whole grid.
    bool route_and_peel(const Blocks& blocks, const GlobalHull& hull) {
        const std::vector<int> owners = block_owners(counts_, ranks_);
        const std::string folder = spill_folder(options_);
        std::optional<RankLists> lists;
        guarded(failure_, [&] { lists.emplace(folder, blocks, owners, rank_, ranks_); });
        agree(failure_);
        for (std::size_t b = lists->first(); b < lists->last(); ++b) {
            mine_.block_points += counts_[b];
            mine_.blocks += counts_[b] > 0;
        }
        route_pass(share_, blocks, *lists, options_, failure_, mine_);
        agree(failure_);
        laps_.lap("route");
        report_progress(options_, 0.25);
        std::optional<BlockRecords> records;
        guarded(failure_, [&] { records.emplace(folder); });
        agree(failure_);
        const BlockLists block_lists = lists->block_lists();
        const PeelContext context{blocks, block_lists, hull, options_, curves()};
        RankPeel peel{context, *lists, *records, curves(), {}, {}, {}};
        peel_rank(peel, counts_, failure_, mine_);
        agree(failure_);
        mine_.windows = peel.local.windows;
        mine_.regrown = peel.local.regrown;
        if (any_rank(failure_.degenerate)) return false;
        laps_.lap("peel");
        reduce_window_stats(peel.local, stats_);
        stats_.spill_bytes = sum_over_ranks(lists->bytes() + records->bytes());
        gather_blocks(blocks, counts_, *lists, *records, sinks_, options_, stats_, laps_, failure_, mine_);
        agree(failure_);
        return true;
    }

    const ShareInput& input_;
    const StreamOptions& options_;
    const Sinks& sinks_;
    int rank_, ranks_;
    StreamStats stats_;
    RankStats mine_;
    StageClock laps_;
    Failure failure_;
    std::unique_ptr<SharePart> part_;  // inputs split by bytes: this rank's part
    Share share_;
    std::vector<std::uint64_t> counts_;  // points per block, over all ranks
};

}  // namespace

Session::Session(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
}

Session::~Session() { MPI_Finalize(); }

int this_rank() { return rank_of_world(); }
int rank_count() { return size_of_world(); }

StreamStats reconstruct_streaming_ranks(const ShareInput& input, const StreamOptions& options, const EdgeSink* edges,
                                        const CurvesSink* curves, RanksReport& report) {
    const Sinks sinks{edges, curves};
    return run_in_arena(options.threads, [&] { return RankRun(input, options, sinks).run(report); });
}

void on_rank_0_then_agree(const std::function<void()>& step) {
    Failure failure;
    if (rank_of_world() == 0) guarded(failure, step);
    agree(failure);
}

void abort_ranks(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();
}

}  // namespace peel::detail::mpi
