#include "port_impl.h"

#include <Common.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <cstring>
#include <limits>
#include <utility>

namespace smx {

namespace {
struct CopyCounter
{
    std::mutex mutex;
    std::deque<CloudCopy> copies;
};
CopyCounter& copyCounter()
{
    static CopyCounter* c = new CopyCounter;  // never destroyed: copies may be counted during exit
    return *c;
}
}  // namespace

void countCloudCopy(const std::string& topic, const std::string& where, size_t points, int64_t stamp)
{
    CopyCounter& c = copyCounter();
    std::lock_guard<std::mutex> lock(c.mutex);
    c.copies.push_back({topic, where, stamp, points});
    if (c.copies.size() > kCloudCopiesKept) c.copies.pop_front();
}

std::vector<CloudCopy> cloudCopies()
{
    CopyCounter& c = copyCounter();
    std::lock_guard<std::mutex> lock(c.mutex);
    return {c.copies.begin(), c.copies.end()};
}

void resetCloudCopies()
{
    CopyCounter& c = copyCounter();
    std::lock_guard<std::mutex> lock(c.mutex);
    c.copies.clear();
}

bool cloudViewsOn()
{
    const char* v = std::getenv("SMX_CLOUD_VIEWS");
    return !(v && std::strcmp(v, "off") == 0);
}

}  // namespace smx

namespace smx::detail {

namespace {
std::string participantName(dds::Participant& p)
{
    return p.get() ? p.get()->get_qos().name().to_string() : std::string("?");
}
}  // namespace

using dds::ReturnCode_t;

void PortStats::record(const msg::Header& h, bool checkSequence)
{
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    ++windowCount_;
    if (h.stamp_ns() > 0) windowLatencyMs_ += (msg::nowNs() - h.stamp_ns()) * 1e-6;
    if (checkSequence) takeSequence(h);
}

void PortStats::takeSequence(const msg::Header& h)
{
    // Bounded: a stranger writing under ever new source names must not grow it.
    if (lastSeq_.size() >= kMaxSources && !lastSeq_.count(h.source())) lastSeq_.clear();
    auto [it, inserted] = lastSeq_.try_emplace(h.source(), h.seq());
    if (!inserted) {
        if (h.seq() > it->second + 1) drops_ += h.seq() - it->second - 1;
        it->second = h.seq();
    }
}

bool PortStats::recordInvalid(const msg::Header& h, const std::string& kind)
{
    std::lock_guard<std::mutex> lock(mutex_);
    ++invalid_;
    takeSequence(h);
    // Kinds are the validators' fixed rule names, but for indexed fields; bounded all the same.
    const std::string& key = invalidKinds_.size() < 64 || invalidKinds_.count(kind) ? kind : std::string("other");
    return ++invalidKinds_[key] == 1;
}

PortStats::Snapshot PortStats::snapshot(bool advance)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (advance) {
        auto now = std::chrono::steady_clock::now();
        double dt = std::chrono::duration<double>(now - windowStart_).count();
        lastRateHz_ = dt > 0 ? windowCount_ / dt : 0;
        lastLatencyMs_ = windowCount_ ? windowLatencyMs_ / windowCount_ : 0;
        windowStart_ = now;
        windowCount_ = 0;
        windowLatencyMs_ = 0;
    }
    return Snapshot{count_, drops_, lastRateHz_, lastLatencyMs_, invalid_, invalidKinds_};
}

InputPort::InputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
                     bool required, Hooks hooks, const std::string& qosProfile)
    : PortBase(std::move(name), std::move(topic), type, required), participant_(p), hooks_(std::move(hooks)),
      sizer_(type.makeTopicType())
{
    reader_ = participant_.createReader(topic_, type_, qosProfile, this);
    const auto& qos = reader_->get_qos();
    const int32_t maxSamples = qos.resource_limits().max_samples;
    if (qos.history().kind == dds::fdds::KEEP_LAST_HISTORY_QOS && qos.history().depth > 0)
        depth_ = static_cast<size_t>(qos.history().depth);
    else
        depth_ = maxSamples > 0 ? static_cast<size_t>(maxSamples) : std::numeric_limits<size_t>::max();
    dds::fdds::DataReaderQos plainQos;
    plain_ = plainCodecFor(type_);
    if (plain_) copier_ = participantName(participant_) + ", input '" + name_ + "'";
    if (plain_ && zeroCopyAllowed(participant_, zeroCopyProblem_) && plainReaderQos(qos, plainQos)) {
        dedupe_ = true;
        try {
            plainReader_ = participant_.createReader(zeroCopyTopic(topic_), plain_->plainType, plainQos, &plainListener_);
        } catch (const std::exception& e) {
            zeroCopyProblem_ = e.what();
            dedupe_ = false;
        }
    }
}

InputPort::~InputPort()
{
    close();
}

void InputPort::close()
{
    if (reader_) {
        // A take() under way ends before closing_ is set; later ones do not touch the reader. No DDS
        // call under takeMutex_ but the take itself (a listener may hold the reader's own lock).
        {
            std::lock_guard<std::mutex> lock(takeMutex_);
            closing_ = true;
        }
        clearQueue();  // returns the loans while their reader exists
    }
    participant_.deleteReader(std::exchange(reader_, nullptr));
    participant_.deleteReader(std::exchange(plainReader_, nullptr));
    clearQueue();
}

bool InputPort::idle()
{
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        if (!queue_.empty()) return false;
    }
    {
        std::lock_guard<std::mutex> lock(takeMutex_);
        if (closing_) return true;
    }
    // Not under takeMutex_: a listener may hold the reader's lock while it waits for it. The readers
    // live until close(), which the host calls only after the drain request has been answered.
    return (!reader_ || reader_->get_unread_count() == 0) && (!plainReader_ || plainReader_->get_unread_count() == 0);
}

void InputPort::clearQueue()
{
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        for (Waiting& w : queue_) {
            if (w.sample) type_.destroy(w.sample);
            if (w.loan) returning_.push_back(std::move(w.loan));
        }
        queue_.clear();
        queueBytes_ = 0;
        loans_ = 0;
        for (void* s : spare_) type_.destroy(s);
        spare_.clear();
    }
    returnLoans();
}

void InputPort::returnLoans()
{
    std::vector<std::unique_ptr<PlainLoan>> loans;
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        loans.swap(returning_);
    }
    // Destroyed here, with none of the port's locks held: return_loan takes the companion reader's
    // lock, which its listener holds while it waits for takeMutex_ (a deadlock seen in cloud_view).
}

void InputPort::setCallback(std::function<void(const void*)> cb)
{
    setCallbacks({std::move(cb), nullptr});
}

void InputPort::setViewCallback(std::function<void(const CloudView&)> cb)
{
    if (!plain_) throw std::logic_error("onView() on input '" + name_ + "' of " + type_.name +
                                        ": views are for PointCloud and LabeledPointCloud");
    setCallbacks({nullptr, std::move(cb)});
}

void InputPort::setCallbacks(const Callbacks& c)
{
    callback_ = c.sample;
    viewCallback_ = c.view;
    // From now on companion samples wait as loans (already queued copies are viewed as they are;
    // loans left for a sample callback are copied at delivery).
    lend_ = static_cast<bool>(viewCallback_);
}

void* InputPort::sampleToFill()
{
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        if (!spare_.empty()) {
            void* s = spare_.back();
            spare_.pop_back();
            return s;
        }
    }
    return type_.create();
}

void InputPort::recycle(void* sample)
{
    // With queueMutex_ held. A spare keeps its vectors' storage: the next sample of the same size is
    // taken without allocating (and faulting in) megabytes again.
    if (spare_.size() < kSpares) spare_.push_back(sample);
    else type_.destroy(sample);
}

void InputPort::on_data_available(dds::fdds::DataReader* reader)
{
    take(reader);
    // Coalesced: one drain queued at a time, the drain delivers everything there is.
    if (!pending_.exchange(true)) hooks_.post([this] { drain(); });
}

void InputPort::PlainListener::on_data_available(dds::fdds::DataReader* reader)
{
    port->takePlain(reader);
    if (!port->pending_.exchange(true)) port->hooks_.post([p = port] { p->drain(); });
}

void InputPort::PlainListener::on_subscription_matched(dds::fdds::DataReader*,
                                                       const dds::fdds::SubscriptionMatchedStatus& info)
{
    port->zeroCopyMatched_ = info.current_count;
}

void InputPort::on_subscription_matched(dds::fdds::DataReader*, const dds::fdds::SubscriptionMatchedStatus& info)
{
    matched_ = info.current_count;
    hooks_.post(hooks_.onMatched);
}

void InputPort::take(dds::fdds::DataReader* reader)
{
    takeLocked(reader);
    returnLoans();  // the loans it dropped for newer samples
}

void InputPort::takeLocked(dds::fdds::DataReader* reader)
{
    std::lock_guard<std::mutex> takeLock(takeMutex_);
    if (closing_) return;
    dds::fdds::SampleInfo info;
    for (;;) {
        void* sample = sampleToFill();
        const bool got = reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK;
        if (!got || !info.valid_data) {
            {
                std::lock_guard<std::mutex> lock(queueMutex_);
                recycle(sample);
            }
            if (got) continue;  // a disposal or unregistration, no data: look further
            break;
        }
        Waiting w;
        w.sample = sample;
        w.bytes = sizer_->getSerializedSizeProvider(sample)();
        const msg::Header& h = type_.header(sample);
        if (plain_) countCopy("serialized -> message", plain_->viewOf(sample).points(), h);
        enqueue(std::move(w), h, info.publication_handle);
    }
}

void InputPort::takePlain(dds::fdds::DataReader* reader)
{
    takePlainLocked(reader);
    returnLoans();
}

void InputPort::takePlainLocked(dds::fdds::DataReader* reader)
{
    std::lock_guard<std::mutex> takeLock(takeMutex_);
    if (closing_) return;
    while (std::unique_ptr<PlainLoan> loan = plain_->take(reader)) {
        const dds::fdds::InstanceHandle_t writer = loan->writer;
        // Being filled, or overwritten before its header was read: lost. One refilled and written
        // again while held (taken early, whole) comes again: enqueue drops it as not newer.
        if (!loan->valid()) continue;
        Waiting w;
        w.plain = true;
        if (lend_) {
            const msg::Header& h = loan->header;
            w.loan = std::move(loan);
            enqueue(std::move(w), h, writer);
            continue;
        }
        w.sample = sampleToFill();
        loan->copyTo(w.sample);
        countCopy("shared sample -> message", plain_->viewOf(w.sample).points(), loan->header);
        if (!loan->valid()) {
            // Overwritten while copied: lost, a gap in the sequence numbers.
            std::lock_guard<std::mutex> lock(queueMutex_);
            recycle(w.sample);
            continue;
        }
        loan.reset();
        w.bytes = sizer_->getSerializedSizeProvider(w.sample)();
        const msg::Header& h = type_.header(w.sample);
        enqueue(std::move(w), h, writer);
    }
}

void InputPort::enqueue(Waiting w, const msg::Header& h, const dds::fdds::InstanceHandle_t& writer)
{
    std::lock_guard<std::mutex> lock(queueMutex_);
    if (dedupe_) {
        // Both ways come from a writer that had a reader without companion besides this one (and
        // for a companion matched in the last kFreshCompanion): the serialized copy is dropped, and
        // so is a sample that comes after a newer one by the other way (the serialized way is the
        // slower), so that the callback sees each sample once and in order.
        const ParticipantKey from = participantOf(writer);
        auto it = std::find_if(newest_.begin(), newest_.end(),
                               [&](const Newest& n) { return n.from == from && n.source == h.source(); });
        if (it == newest_.end()) {
            if (newest_.size() >= kNewest) newest_.clear();  // writers come and go
            newest_.push_back({from, h.source(), h.seq(), w.plain});
        } else {
            it->plain = it->plain || w.plain;
            if (it->plain && h.seq() <= it->seq) {
                if (w.sample) recycle(w.sample);
                if (w.loan) returning_.push_back(std::move(w.loan));
                return;
            }
            it->seq = std::max(it->seq, h.seq());
        }
    }
    const bool loan = static_cast<bool>(w.loan);
    queueBytes_ += w.bytes;
    loans_ += loan;
    queue_.push_back(std::move(w));
    // Bounded by count and by bytes (the newest stays even when it alone is over the bytes), and
    // loans by what the writer keeps.
    while (queue_.size() > depth_ || (queueBytes_ > kQueueBytes && queue_.size() > 1)) dropOldest(false);
    if (loans_ > static_cast<size_t>(kHeldLoans)) dropOldest(true);
}

void InputPort::dropOldest(bool loan)
{
    auto it = queue_.begin();
    if (loan) {
        while (it != queue_.end() && !it->loan) ++it;
        if (it == queue_.end()) return;
    }
    queueBytes_ -= it->bytes;
    loans_ -= static_cast<bool>(it->loan);
    if (it->sample) recycle(it->sample);
    if (it->loan) returning_.push_back(std::move(it->loan));  // returned once the locks are let go
    queue_.erase(it);
}

void InputPort::drain()
{
    pending_ = false;
    if (!hooks_.accepting()) return;
    Waiting w;
    bool more = false;
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        if (queue_.empty()) return;
        w = std::move(queue_.front());
        queue_.pop_front();
        queueBytes_ -= w.bytes;
        loans_ -= static_cast<bool>(w.loan);
        more = !queue_.empty();
    }
    struct Recycle
    {
        InputPort* port;
        Waiting& w;
        ~Recycle()
        {
            w.loan.reset();  // back to the reader
            if (!w.sample) return;
            std::lock_guard<std::mutex> lock(port->queueMutex_);
            port->recycle(w.sample);
        }
    } recycleAfter{this, w};
    // A loan whose sample the writer reused while it waited is lost (a gap in the sequence numbers).
    if (!w.loan || w.loan->valid()) {
        const msg::Header& h = w.loan ? w.loan->header : type_.header(w.sample);
        const msg::Problem problem = w.loan ? w.loan->validate() : type_.validate(w.sample);
        if (!problem.ok()) {
            if (stats_.recordInvalid(h, problem.kind) && hooks_.firstInvalid) hooks_.firstInvalid(*this, h, problem);
        } else {
            deliverValid(w, h);
        }
    }
    // One sample per task: a property change, swap or timer queued meanwhile comes before the next
    // one. Failed or disconnected in the callback: the rest waits.
    if (more && hooks_.accepting() && !pending_.exchange(true)) hooks_.post([this] { drain(); });
}

void InputPort::deliverValid(Waiting& w, const msg::Header& h)
{
    stats_.record(h, true);
    if (w.plain) ++zeroCopyCount_;
    if (viewCallback_) {
        CloudView view = w.loan ? w.loan->view() : plain_->viewOf(w.sample);
        if (w.loan) {
            view.token_ = w.loan.get();
            view.check_ = [](const void* loan) { return static_cast<const PlainLoan*>(loan)->valid(); };
        }
        hooks_.deliver([this, &view] { viewCallback_(view); });
        // Detected after the fact: the callback read a sample that its writer was overwriting.
        if (w.loan && !w.loan->valid() && stats_.recordInvalid(h, "overwritten while read") && hooks_.firstOverwritten)
            hooks_.firstOverwritten(*this, h);
        return;
    }
    if (!callback_) return;
    if (w.loan) {
        // Lent for a view callback that a swap has since replaced by a sample callback.
        w.sample = sampleToFill();
        w.loan->copyTo(w.sample);
        countCopy("shared sample -> message", plain_->viewOf(w.sample).points(), h);
        if (!w.loan->valid()) return;  // overwritten while copied: lost
    }
    hooks_.deliver([this, &w] { callback_(w.sample); });
}

OutputPort::OutputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
                       std::string source, const std::string& qosProfile)
    : PortBase(std::move(name), std::move(topic), type, false), participant_(p), source_(std::move(source))
{
    writer_ = participant_.createWriter(topic_, type_, qosProfile, this);
    dds::fdds::DataWriterQos plainQos;
    plain_ = plainCodecFor(type_);
    if (plain_) copier_ = participantName(participant_) + ", output '" + name_ + "'";
    if (plain_ && zeroCopyAllowed(participant_, zeroCopyProblem_) && plainWriterQos(writer_->get_qos(), plainQos)) {
        try {
            plainWriter_ = participant_.createWriter(zeroCopyTopic(topic_), plain_->plainType, plainQos, &plainListener_);
        } catch (const std::exception& e) {
            zeroCopyProblem_ = e.what();
        }
    }
}

OutputPort::~OutputPort()
{
    close();
    if (spare_) type_.destroy(spare_);
}

void OutputPort::close()
{
    std::lock_guard<std::mutex> lock(writeMutex_);
    for (void* s : lent_) plainWriter_->discard_loan(s);  // the loans left go with the writer
    lent_.clear();
    participant_.deleteWriter(std::exchange(writer_, nullptr));
    participant_.deleteWriter(std::exchange(plainWriter_, nullptr));
}

bool OutputPort::waitAcknowledged(std::chrono::milliseconds timeout)
{
    std::lock_guard<std::mutex> lock(writeMutex_);
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (dds::fdds::DataWriter* w : {writer_, plainWriter_}) {
        if (!w) continue;
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(until - std::chrono::steady_clock::now());
        if (left.count() <= 0) return false;
        eprosima::fastrtps::Duration_t d(static_cast<int32_t>(left.count() / 1000000000),
                                         static_cast<uint32_t>(left.count() % 1000000000));
        if (w->wait_for_acknowledgments(d) != dds::ReturnCode_t::RETCODE_OK) return false;
    }
    return true;
}

void OutputPort::stamp(msg::Header& h)
{
    h.source(source_);
    h.seq(++seq_);
    if (h.stamp_ns() == 0) h.stamp_ns(msg::nowNs());
}

OutputPort::Route OutputPort::route()
{
    // Plain to the readers of this machine that have a companion; serialized while any other reader
    // is matched (another machine, a tool such as smx topic echo). Each zero-copy input has both
    // readers in its participant: readers_ tells who lacks one.
    Route r;
    if (!plainWriter_) {
        r.serialized = true;
        return r;
    }
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> readersLock(readersMutex_);
    for (const auto& [participant, n] : readers_) {
        r.plain = r.plain || n.companion > 0;
        r.serialized = r.serialized || n.topic > n.companion ||
                       (n.topic > 0 && n.companion > 0 && now - n.companionSince < kFreshCompanion);
    }
    return r;
}

bool OutputPort::publish(void* sample)
{
    msg::Header& h = type_.mutableHeader(sample);
    stamp(h);
    std::lock_guard<std::mutex> lock(writeMutex_);
    if (!writer_) return false;
    // Serialized too when the sample does not fit the plain type.
    const Route r = route();
    const bool plain = r.plain && plain_->fits(sample) && plain_->write(plainWriter_, sample);
    if (plain) countCopy("message -> shared sample", plain_->viewOf(sample).points(), h);
    bool sent = plain;
    // DataWriter::write(void*) returns bool in Fast DDS 2.x.
    if (!plain || r.serialized) {
        sent = writer_->write(sample) || sent;
        if (plain_) countCopy("message -> serialized", plain_->viewOf(sample).points(), h);
    }
    if (!sent) return false;
    stats_.record(h, false);
    if (plain) ++zeroCopyCount_;
    return true;
}

void* OutputPort::takeSpare()
{
    std::lock_guard<std::mutex> lock(spareMutex_);
    void* s = spare_ ? spare_ : type_.create();
    spare_ = nullptr;
    return s;
}

void OutputPort::putSpare(void* msg)
{
    // One kept: its vectors' storage serves the next cloud of the same size without allocating.
    std::lock_guard<std::mutex> lock(spareMutex_);
    if (spare_) type_.destroy(spare_);
    spare_ = msg;
}

CloudLoan OutputPort::loan(uint32_t width, uint32_t height)
{
    if (!plain_) {
        throw std::logic_error("loan() on output '" + name_ + "' of " + type_.name +
                               ": loans are for PointCloud and LabeledPointCloud");
    }
    CloudLoan::Fields f;
    const size_t n = size_t{width} * height;
    {
        // Plain only when some reader takes it so: else the sample would be copied out again.
        std::lock_guard<std::mutex> lock(writeMutex_);
        if (plainWriter_ && n > 0 && n <= kPlainMaxPoints && route().plain &&
            plain_->loan(plainWriter_, width, height, f)) {
            lent_.insert(f.handle);
            return CloudLoan(this, width, height, f);
        }
    }
    plain_->prepare(takeSpare(), width, height, f);
    return CloudLoan(this, width, height, f);
}

bool OutputPort::publishLoan(CloudLoan& loan)
{
    if (!loan) return false;
    void* handle = loan.handle();
    const bool lentPlain = loan.zeroCopy();
    msg::Header h;
    h.frame_id(std::move(loan.frameId));
    h.stamp_ns(loan.stampNs);
    loan.reset();
    if (!lentPlain) {
        type_.mutableHeader(handle) = h;
        const bool ok = publish(handle);
        putSpare(handle);
        return ok;
    }
    stamp(h);
    std::lock_guard<std::mutex> lock(writeMutex_);
    if (!lent_.erase(handle)) return false;  // the port was closed meanwhile (and discarded it)
    const Route r = route();
    // A reader without companion (or none left with one) gets a copy of the loan, serialized. The
    // copy is taken before the loan goes to DDS, but written after it, as publish() does: a fresh
    // companion's reader keeps whichever comes first, and the zero-copy sample should.
    void* m = nullptr;
    if (r.serialized || !r.plain) {
        m = takeSpare();
        plain_->toMessage(handle, h, m);
        countCopy("loan -> message", plain_->viewOf(m).points(), h);
    }
    bool plain = false;
    if (r.plain) {
        plain = plain_->writeLoan(plainWriter_, handle, h);
    } else {
        plainWriter_->discard_loan(handle);
    }
    bool sent = false;
    if (m) {
        sent = writer_->write(m);
        countCopy("message -> serialized", plain_->viewOf(m).points(), h);
        putSpare(m);
    }
    if (!sent && !plain) return false;
    stats_.record(h, false);
    if (plain) ++zeroCopyCount_;
    return true;
}

void OutputPort::discardLoan(CloudLoan& loan) noexcept
{
    void* handle = loan.handle();
    const bool lentPlain = loan.zeroCopy();
    loan.reset();
    if (!handle) return;
    if (!lentPlain) {
        putSpare(handle);
        return;
    }
    std::lock_guard<std::mutex> lock(writeMutex_);
    if (lent_.erase(handle)) plainWriter_->discard_loan(handle);
}

void OutputPort::PlainListener::on_publication_matched(dds::fdds::DataWriter*,
                                                       const dds::fdds::PublicationMatchedStatus& info)
{
    port->zeroCopyMatched_ = info.current_count;
    port->track(info, true);
}

void OutputPort::track(const dds::fdds::PublicationMatchedStatus& info, bool plain)
{
    std::lock_guard<std::mutex> lock(readersMutex_);
    const ParticipantKey key = participantOf(info.last_subscription_handle);
    Readers& r = readers_[key];
    (plain ? r.companion : r.topic) += info.current_count_change;
    if (plain && info.current_count_change > 0) r.companionSince = std::chrono::steady_clock::now();
    if (r.topic <= 0 && r.companion <= 0) readers_.erase(key);
}

void OutputPort::on_publication_matched(dds::fdds::DataWriter*, const dds::fdds::PublicationMatchedStatus& info)
{
    matched_ = info.current_count;
    track(info, false);
}

}  // namespace smx::detail
