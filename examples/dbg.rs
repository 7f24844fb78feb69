fn main() {
    for path in std::env::args().skip(1) {
        let b = kinema_bvh::load(&path).unwrap();
        let rig = kinema::pose::Rig::new(&b.skeleton, b.motion.channel_count).unwrap();
        let s = kinema::analysis::typical_pose_size(&rig, &b.motion, Default::default());
        let up = kinema::analysis::guess_up_axis(s);
        println!(
            "{:40} {:?} {:?} {:?}",
            path.rsplit('/').next().unwrap(),
            s,
            up,
            kinema::analysis::guess_units(s[up.index()])
        );
    }
}
