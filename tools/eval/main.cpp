// smx_eval: offline evaluations of smx's algorithm libraries (also reached as `smx eval ...`).
#include "push_verification.h"
#include "visual_collision.h"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv)
{
    CLI::App app{"smx eval: offline evaluations of the perception loop"};
    app.name("smx eval");
    app.require_subcommand(1);
    int status = smx::eval::kOk;

    smx::eval::PushVerificationOptions pv;
    CLI::App* cmd = app.add_subcommand(
        "push-verification",
        "LCCP (P1, ground plane removed) and verification by pushing on every scene x seed; "
        "WOv, fp, fn, F_os, F_us, coverage and false positives after each push");
    cmd->add_option("--seeds", pv.seeds, "seeds per scene (noise of the rendered clouds)")->check(CLI::Range(1, 1000));
    cmd->add_option("--scenes", pv.scenes, "glob of scene files")->capture_default_str();
    cmd->add_option("--out", pv.out, "output folder for report.json (and the pictures)")->capture_default_str();
    cmd->add_option("--pushes", pv.pushes, "verified pushes per run")->check(CLI::Range(1, 20))->capture_default_str();
    cmd->add_flag("--pictures", pv.pictures,
                  "also write <scene>_s<seed>_{input,truth,lccp,push<k>}.png per run into the output folder");
    cmd->callback([&] { status = smx::eval::runPushVerification(pv); });

    smx::eval::VisualCollisionOptions vc;
    CLI::App* vcmd = app.add_subcommand(
        "visual-collision",
        "visual collision detection in the simulator (Schiebener et al., section V): detection rate by displacement "
        "(Table I) and by direction (Table II), false alarms with a moving head and a moving distractor");
    vcmd->add_option("--trials", vc.trials, "trials per displacement and per direction")->check(CLI::Range(1, 100000))->capture_default_str();
    vcmd->add_option("--scenes", vc.scenes, "glob of grasp scene files (each with a grasp `expect: success`)")->capture_default_str();
    vcmd->add_option("--out", vc.out, "output folder for report.json (and the pictures)")->capture_default_str();
    vcmd->add_option("--false-alarm-frames", vc.false_alarm_frames, "frames per scene in the false-alarm run")
        ->check(CLI::Range(2, 100000))->capture_default_str();
    vcmd->add_option("--seed", vc.seed, "seed of the trials' random choices")->capture_default_str();
    vcmd->add_flag("--pictures", vc.pictures, "Fig. 4 PNGs of every missed detection and false alarm");
    bool onlyDetection = false, onlyCorrections = false;
    vcmd->add_flag("--detection-only", onlyDetection, "only Tables I, II and the false alarms");
    vcmd->add_flag("--corrections-only", onlyCorrections, "only Fig. 5 (the corrective reactions)");
    vcmd->add_option("--correction-grasps", vc.correction_grasps, "at most this many colliding grasps in Fig. 5 (0: all)")
        ->check(CLI::Range(0, 10000))->capture_default_str();
    vcmd->add_option("--region-offset", vc.region_offset,
                     "m from the palm along the approach to the region's centre (default: the detector's)")
        ->check(CLI::Range(0.0, 1.0));
    vcmd->add_option("--hand", vc.hand,
                     "the hand pose the detector gets: tracked (the HandTracker from noisy forward kinematics, III-A) "
                     "or perfect (the simulator's)")
        ->check(CLI::IsMember({"tracked", "perfect"}))
        ->capture_default_str();
    vcmd->add_option("--threads", vc.threads, "Fig. 5 trials run side by side")
        ->check(CLI::Range(1, 64))->capture_default_str();
    vcmd->callback([&] {
        vc.detection = !onlyCorrections;
        vc.corrections = !onlyDetection;
        status = smx::eval::runVisualCollision(vc);
    });

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return smx::eval::kBadInput;
    } catch (const std::exception& e) {
        std::cerr << "smx eval: error: " << e.what() << "\n";
        return smx::eval::kFailure;
    }
    return status;
}
