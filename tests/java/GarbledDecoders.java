// The Java types of troupe_lcm.jar (lcm-spy's, and a Java client's) meet garbled
// messages as the C++ and Python ones do: a count or a string length that the
// message cannot hold is refused with an IOException before anything is
// allocated for it. Run with a small heap (-Xmx32m): an unchecked decoder then
// fails with OutOfMemoryError or NegativeArraySizeException instead.
//   java -Xmx32m -cp ... GarbledDecoders TROUPE_LCM_JAR
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.io.IOException;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.ByteBuffer;
import java.util.ArrayList;
import java.util.Enumeration;
import java.util.List;
import java.util.jar.JarEntry;
import java.util.jar.JarFile;

public class GarbledDecoders {
    interface Decoder { Object decode(byte[] data) throws IOException; }

    interface Encoder { void encode(java.io.DataOutput out) throws Exception; }

    static int failures = 0;

    static byte[] bytes_of(Encoder e) throws Exception {
        ByteArrayOutputStream buffer = new ByteArrayOutputStream();
        e.encode(new DataOutputStream(buffer));
        return buffer.toByteArray();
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

    // A message of the type with every string "", every array of a count empty and every struct
    // within filled the same way: a message each field of which the sweep below can garble.
    static Object filled(Class<?> type) throws Exception {
        Object o = type.getDeclaredConstructor().newInstance();
        for (Field f : type.getFields()) {
            if (Modifier.isStatic(f.getModifiers())) continue;
            Class<?> t = f.getType();
            if (t == String.class) {
                f.set(o, "");
            } else if (t.isArray()) {
                Object array = f.get(o);
                if (array == null) {
                    f.set(o, java.lang.reflect.Array.newInstance(t.getComponentType(), 0));  // sized by a count: empty
                } else if (!t.getComponentType().isPrimitive()) {
                    // A fixed size: allocated by the constructor, its elements not.
                    for (int i = 0; i < java.lang.reflect.Array.getLength(array); ++i)
                        java.lang.reflect.Array.set(array, i, t.getComponentType() == String.class ? "" : filled(t.getComponentType()));
                }
            } else if (!t.isPrimitive()) {
                f.set(o, filled(t));
            }
        }
        return o;
    }

    // Every type of the jar, each 4-byte word of its message after the fingerprint set to counts no
    // message holds: each decode either succeeds (the word was not a count) or throws an IOException.
    static void sweep(String jar) throws Exception {
        List<Class<?>> types = new ArrayList<>();
        try (JarFile j = new JarFile(jar)) {
            for (Enumeration<JarEntry> e = j.entries(); e.hasMoreElements();) {
                String name = e.nextElement().getName();
                if (name.matches("troupe_lcm/[a-z0-9_]+_t\\.class"))
                    types.add(Class.forName(name.replace('/', '.').replace(".class", "")));
            }
        }
        int decodes = 0, refused = 0;
        for (Class<?> type : types) {
            Object message = filled(type);
            byte[] bytes = bytes_of(out -> type.getMethod("encode", java.io.DataOutput.class).invoke(message, out));
            java.lang.reflect.Constructor<?> decode = type.getConstructor(byte[].class);
            for (int at = 8; at + 4 <= bytes.length; ++at)
                for (int value : new int[] {Integer.MAX_VALUE, 1 << 30, 1 << 20, -1, Integer.MIN_VALUE}) {
                    ++decodes;
                    try {
                        decode.newInstance((Object) with_int_at(bytes, at, value));
                    } catch (java.lang.reflect.InvocationTargetException e) {
                        if (e.getCause() instanceof IOException) { ++refused; continue; }
                        System.out.println("FAIL " + type.getSimpleName() + " with " + value + " at byte " + at + ": " + e.getCause());
                        ++failures;
                    }
                }
        }
        if (types.size() < 20) { System.out.println("FAIL only " + types.size() + " types in " + jar); ++failures; }
        System.out.println("sweep: " + types.size() + " types, " + decodes + " garbled decodes, " + refused + " refused, the rest decoded");
    }

    // The message with a 4-byte word set. Each named case below garbles byte 24, its count or length: an
    // 8-byte fingerprint, then 16 bytes of fields (four floats, or two int64s).
    static byte[] with_int_at(byte[] message, int at, int value) {
        byte[] copy = message.clone();
        ByteBuffer.wrap(copy).putInt(at, value);
        return copy;
    }

    public static void main(String[] args) throws Exception {
        troupe_lcm.laser_data_t laser = new troupe_lcm.laser_data_t();
        laser.count = 3;
        laser.ranges_m = new float[] {0.5f, 1.0f, 1.5f};
        byte[] laser_bytes = bytes_of(laser::encode);
        troupe_lcm.laser_data_t back = new troupe_lcm.laser_data_t(laser_bytes);
        if (back.count != 3 || back.ranges_m[2] != 1.5f) { System.out.println("FAIL a real scan does not decode"); ++failures; }
        Decoder as_laser = troupe_lcm.laser_data_t::new;
        expect_refused("laser count 2^30", as_laser, with_int_at(laser_bytes, 24, 1 << 30), "laser_data_t.ranges_m");
        expect_refused("laser count -1", as_laser, with_int_at(laser_bytes, 24, -1), "laser_data_t.ranges_m");
        // Four ranges claimed, three there: cut short, as lcm-gen's decoder always found.
        expect_refused("laser count 4 of 3", as_laser, with_int_at(laser_bytes, 24, 4), "laser_data_t.ranges_m");

        troupe_lcm.readings_bundle_t bundle = new troupe_lcm.readings_bundle_t();
        bundle.robots = new troupe_lcm.robot_data_t[0];
        byte[] bundle_bytes = bytes_of(bundle::encode);
        if (new troupe_lcm.readings_bundle_t(bundle_bytes).robots_count != 0) { System.out.println("FAIL an empty bundle does not decode"); ++failures; }
        expect_refused("bundle of 2^28 robots", troupe_lcm.readings_bundle_t::new, with_int_at(bundle_bytes, 24, 1 << 28),
                       "readings_bundle_t.robots");

        troupe_lcm.header_t header = new troupe_lcm.header_t();
        header.robot = "robot0";
        byte[] header_bytes = bytes_of(header::encode);
        if (!new troupe_lcm.header_t(header_bytes).robot.equals("robot0")) { System.out.println("FAIL a header does not decode"); ++failures; }
        Decoder as_header = troupe_lcm.header_t::new;
        expect_refused("name length 2^31-1", as_header, with_int_at(header_bytes, 24, Integer.MAX_VALUE), "header_t.robot");
        expect_refused("name length 0", as_header, with_int_at(header_bytes, 24, 0), "header_t.robot");
        expect_refused("name length INT_MIN", as_header, with_int_at(header_bytes, 24, Integer.MIN_VALUE), "header_t.robot");

        sweep(args[0]);
        System.out.println(failures == 0 ? "every garbled count and length refused" : failures + " failure(s)");
        System.exit(failures == 0 ? 0 : 1);
    }
}
