// The Java types of troupe_lcm.jar (lcm-spy's, and a Java client's) meet garbled
// messages as the C++ and Python ones do: a count or a string length that the
// message cannot hold is refused with an IOException before anything is
// allocated for it. Run with a small heap (-Xmx32m): an unchecked decoder then
// fails with OutOfMemoryError or NegativeArraySizeException instead.
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.io.IOException;
import java.nio.ByteBuffer;

public class GarbledDecoders {
    interface Decoder { Object decode(byte[] data) throws IOException; }

    interface Encoder { void encode(java.io.DataOutput out) throws IOException; }

    static int failures = 0;

    static byte[] bytes_of(Encoder e) throws IOException {
        ByteArrayOutputStream buffer = new ByteArrayOutputStream();
        e.encode(new DataOutputStream(buffer));
        return buffer.toByteArray();
    }

    // Every message below has its count or length at byte 24: an 8-byte
    // fingerprint, then 16 bytes of fields (four floats, or two int64s).
    static byte[] with_int_at_24(byte[] message, int value) {
        byte[] copy = message.clone();
        ByteBuffer.wrap(copy).putInt(24, value);
        return copy;
    }

    static void expect_refused(String what, Decoder d, byte[] data, String field) {
        try {
            d.decode(data);
            System.out.println("FAIL " + what + ": decoded");
            ++failures;
        } catch (IOException e) {
            if (e.getMessage() == null || !e.getMessage().contains(field)) {
                System.out.println("FAIL " + what + ": refused without naming " + field + ": " + e.getMessage());
                ++failures;
            } else {
                System.out.println("ok   " + what + ": " + e.getMessage());
            }
        } catch (Throwable t) {
            System.out.println("FAIL " + what + ": " + t);
            ++failures;
        }
    }

    public static void main(String[] args) throws Exception {
        troupe_lcm.laser_data_t laser = new troupe_lcm.laser_data_t();
        laser.count = 3;
        laser.ranges_m = new float[] {0.5f, 1.0f, 1.5f};
        byte[] laser_bytes = bytes_of(laser::encode);
        troupe_lcm.laser_data_t back = new troupe_lcm.laser_data_t(laser_bytes);
        if (back.count != 3 || back.ranges_m[2] != 1.5f) { System.out.println("FAIL a real scan does not decode"); ++failures; }
        Decoder as_laser = troupe_lcm.laser_data_t::new;
        expect_refused("laser count 2^30", as_laser, with_int_at_24(laser_bytes, 1 << 30), "laser_data_t.ranges_m");
        expect_refused("laser count -1", as_laser, with_int_at_24(laser_bytes, -1), "laser_data_t.ranges_m");
        // Four ranges claimed, three there: cut short, as lcm-gen's decoder always found.
        expect_refused("laser count 4 of 3", as_laser, with_int_at_24(laser_bytes, 4), "laser_data_t.ranges_m");

        troupe_lcm.readings_bundle_t bundle = new troupe_lcm.readings_bundle_t();
        bundle.robots = new troupe_lcm.robot_data_t[0];
        byte[] bundle_bytes = bytes_of(bundle::encode);
        if (new troupe_lcm.readings_bundle_t(bundle_bytes).robots_count != 0) { System.out.println("FAIL an empty bundle does not decode"); ++failures; }
        expect_refused("bundle of 2^28 robots", troupe_lcm.readings_bundle_t::new, with_int_at_24(bundle_bytes, 1 << 28),
                       "readings_bundle_t.robots");

        troupe_lcm.header_t header = new troupe_lcm.header_t();
        header.robot = "robot0";
        byte[] header_bytes = bytes_of(header::encode);
        if (!new troupe_lcm.header_t(header_bytes).robot.equals("robot0")) { System.out.println("FAIL a header does not decode"); ++failures; }
        Decoder as_header = troupe_lcm.header_t::new;
        expect_refused("name length 2^31-1", as_header, with_int_at_24(header_bytes, Integer.MAX_VALUE), "header_t.robot");
        expect_refused("name length 0", as_header, with_int_at_24(header_bytes, 0), "header_t.robot");
        expect_refused("name length INT_MIN", as_header, with_int_at_24(header_bytes, Integer.MIN_VALUE), "header_t.robot");

        System.out.println(failures == 0 ? "every garbled count and length refused" : failures + " failure(s)");
        System.exit(failures == 0 ? 0 : 1);
    }
}
