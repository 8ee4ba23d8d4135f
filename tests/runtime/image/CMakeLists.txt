caustics_add_test(image_test SOURCES image_test.cpp LIBS caustics_image)
