#include "runStatus.H"
#include "pseudoTimeControl.H"
#include "OFstream.H"
#include "OSspecific.H"
#include "error.H"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <iomanip>

// * * * * * * * * * * * * * * * * Helpers  * * * * * * * * * * * * * * * * //

namespace
{

std::string
jsonString(const std::string& s)
{
    std::ostringstream os;
    os << '"';
    for (const char c : s)
    {
        switch (c)
        {
            case '"':
                os << "\\\"";
                break;
            case '\\':
                os << "\\\\";
                break;
            case '\n':
                os << "\\n";
                break;
            case '\t':
                os << "\\t";
                break;
            case '\r':
                os << "\\r";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20)
                {
                    os << "\\u" << std::hex << std::setw(4) << std::setfill('0')
                       << int(c) << std::dec;
                }
                else
                {
                    os << c;
                }
        }
    }
    os << '"';
    return os.str();
}

//- A number at full precision; null where it is not finite or not set
std::string
jsonNumber(const Foam::scalar x)
{
    if (!std::isfinite(x) || std::abs(x) >= 0.5 * Foam::GREAT)
    {
        return "null";
    }
    std::ostringstream os;
    os << std::setprecision(17) << x;
    return os.str();
}

} // End anonymous namespace


Foam::runStatus* Foam::runStatus::current_ = nullptr;


void
Foam::runStatus::atExit()
{
    // std::exit from a FatalError (serial and parallel) comes here; a normal
    // end has ended_ set, a signal does not come here at all
    runStatus* s = current_;
    if (!s || s->ended_)
    {
        return;
    }
    s->endReason_ = s->failure_.empty() ? word("fatal") : s->failure_;
    std::string msg = FatalError.message();
    if (msg.empty())
    {
        msg = FatalIOError.message();
    }
    // the message as the log shows it, without its trailing blank lines
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
    {
        msg.pop_back();
    }
    s->message_ = msg;
    s->ended_ = true;
    s->write();
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::runStatus::runStatus(const Time& runTime)
    : runTime_(runTime),
      file_(
          runTime.globalPath() / "postProcessing" / "granularFoam"
          / "status.json"
      ),
      control_(nullptr),
      limits_(nullptr),
      acceptedSteps_(0),
      endReason_("running"),
      message_(),
      failure_(),
      ended_(false)
{
    if (Pstream::master())
    {
        mkDir(file_.path());
    }
    current_ = this;
    static bool registered = false;
    if (!registered)
    {
        std::atexit(&runStatus::atExit);
        registered = true;
    }
    write();
}


Foam::runStatus::~runStatus()
{
    if (current_ == this)
    {
        current_ = nullptr;
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void
Foam::runStatus::track(
    const pseudoTimeControl& control, const stepLimits& limits
)
{
    control_ = &control;
    limits_ = &limits;
}


void
Foam::runStatus::failing(const word& reason)
{
    if (current_)
    {
        current_->failure_ = reason;
    }
}


void
Foam::runStatus::end(const word& reason, const std::string& message)
{
    endReason_ = reason;
    message_ = message;
    ended_ = true;
    write();
}


void
Foam::runStatus::write() const
{
    if (!Pstream::master())
    {
        return;
    }
    const scalar tol = control_ ? control_->steadyTolerance() : 0;
    std::string steady = "null";
    if (control_ && control_->steady())
    {
        steady = "true";
    }
    else if (tol > 0 && endReason_ != "running" && endReason_ != "fatal")
    {
        steady = "false";
    }

    std::ostringstream os;
    os << "{\n"
       << "  \"solver\": \"granularFoam\",\n"
       << "  \"format\": 1,\n"
       << "  \"endReason\": " << jsonString(endReason_) << ",\n"
       << "  \"message\": " << jsonString(message_) << ",\n"
       << "  \"steady\": " << steady << ",\n"
       << "  \"time\": " << jsonNumber(runTime_.value()) << ",\n"
       << "  \"timeName\": " << jsonString(runTime_.timeName()) << ",\n"
       << "  \"residual\": "
       << (control_ ? jsonNumber(control_->residual()) : "null") << ",\n"
       << "  \"steadyTolerance\": " << jsonNumber(tol) << ",\n"
       << "  \"acceptedSteps\": " << acceptedSteps_ << ",\n"
       << "  \"rejectedSteps\": " << (control_ ? control_->rejectedSteps() : 0)
       << ",\n";
    const stepLimits none;
    const stepLimits& l = limits_ ? *limits_ : none;
    os << "  \"boundedSteps\": " << l.boundedSteps << ",\n"
       << "  \"limitedSteps\": " << l.steps << ",\n"
       << "  \"limits\": {\"wallClamp\": " << l.wallClampSteps
       << ", \"kappaFloor\": " << l.kappaFloorSteps
       << ", \"kappaNegative\": " << l.kappaNegativeSteps
       << ", \"wallKappaFloor\": " << l.wallKappaFloorSteps
       << ", \"ektDropped\": " << l.ektDroppedSteps << "},\n"
       << "  \"lastLimits\": "
       << (l.steps ? jsonString(l.lastText) : std::string("null")) << "\n"
       << "}\n";

    // atomically: a reader sees the old file or the new one, never half
    const std::string path = file_;
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f)
    {
        return;
    }
    const std::string text = os.str();
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) == 0 && ok)
    {
        std::rename(tmp.c_str(), path.c_str());
    }
    else
    {
        std::remove(tmp.c_str());
    }
}
