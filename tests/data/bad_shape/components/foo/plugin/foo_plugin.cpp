SMX_REGISTER_COMPONENT(smx::foo::Foo, "Foo")
